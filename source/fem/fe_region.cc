#include <perideal/base/collective_error.h>
#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/fem/fe_region.h>
#include <perideal/fem/field_frame.h>
#include <perideal/fem/lanczos.h>
#include <perideal/fem/lumped_mass.h>
#include <perideal/fem/matrix_free_force.h>
#include <perideal/geometry/probe_points.h>
#include <perideal/materials/stress_measures.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

namespace perideal
{
  namespace FEM
  {
    using dealii::Point;
    using dealii::SymmetricTensor;
    using dealii::Tensor;
    using dealii::types::global_dof_index;

    namespace
    {
      double
      evaluate(const dealii::FunctionParser<3> &f,
               const Point<3>                  &p,
               const unsigned int               component,
               const double                     t)
      {
        dealii::FunctionParser<3> &g =
          const_cast<dealii::FunctionParser<3> &>(f);
        g.set_time(t);
        return g.value(p, component);
      }

      /**
       * k(p) = h sqrt(lambda_max) / 2 of one 1D element of length h with
       * the lumped mass of compute_lumped_mass(): the stable step of a
       * uniform mesh of such elements is h / (c k(p)). k(1) = 1,
       * k(2) = sqrt(6).
       */
      double
      element_frequency_factor(const unsigned int p)
      {
        // Lagrange basis on the Gauss-Lobatto nodes of [0, 1].
        const dealii::QGaussLobatto<1> nodes(p + 1);
        const unsigned int             n = p + 1;
        auto basis_derivative = [&](const unsigned int i, const double x) {
          double sum = 0;
          for (unsigned int k = 0; k < n; ++k)
            if (k != i)
              {
                double prod = 1. / (nodes.point(i)[0] - nodes.point(k)[0]);
                for (unsigned int m = 0; m < n; ++m)
                  if (m != i && m != k)
                    prod *= (x - nodes.point(m)[0]) /
                            (nodes.point(i)[0] - nodes.point(m)[0]);
                sum += prod;
              }
          return sum;
        };
        const dealii::QGauss<1>          gauss(p + 1);
        std::vector<std::vector<double>> K(n, std::vector<double>(n, 0.));
        for (unsigned int q = 0; q < gauss.size(); ++q)
          for (unsigned int i = 0; i < n; ++i)
            for (unsigned int j = 0; j < n; ++j)
              K[i][j] += basis_derivative(i, gauss.point(q)[0]) *
                         basis_derivative(j, gauss.point(q)[0]) *
                         gauss.weight(q);
        std::vector<double> m(n);
        for (unsigned int i = 0; i < n; ++i)
          m[i] = p == 1 ? 0.5 : nodes.weight(i);
        // Power iteration on M^-1 K with the M inner product; start from
        // the alternating vector, which is close to the highest mode.
        std::vector<double> x(n), y(n);
        for (unsigned int i = 0; i < n; ++i)
          x[i] = (i % 2 ? -1. : 1.) * (1. + 0.1 * i);
        double lambda = 0;
        for (unsigned int it = 0; it < 500; ++it)
          {
            double xKx = 0, xMx = 0;
            for (unsigned int i = 0; i < n; ++i)
              {
                y[i] = 0;
                for (unsigned int j = 0; j < n; ++j)
                  y[i] += K[i][j] * x[j];
                xKx += x[i] * y[i];
                xMx += x[i] * m[i] * x[i];
                y[i] /= m[i];
              }
            lambda      = xKx / xMx;
            double norm = 0;
            for (unsigned int i = 0; i < n; ++i)
              norm = std::max(norm, std::abs(y[i]));
            for (unsigned int i = 0; i < n; ++i)
              x[i] = y[i] / norm;
          }
        return std::sqrt(lambda) / 2.;
      }

      /** A position-dependent pseudo-random number in [-1, 1]: the same
       * start vector for any partition of the mesh. */
      double
      position_noise(const Point<3> &p, const unsigned int c)
      {
        const double s = std::sin(12.9898 * p[0] * 1e3 + 78.233 * p[1] * 1e3 +
                                  37.719 * p[2] * 1e3 + 1.7 * c) *
                         43758.5453;
        return 2. * (s - std::floor(s)) - 1.;
      }

      /** The internal force kernel "Finite elements/Internal force kernel"
       * names: deal.II's matrix-free evaluation or the cell loop. */
      std::unique_ptr<ForceKernel>
      make_force_kernel(const bool                               matrix_free,
                        const dealii::Mapping<3>                &mapping,
                        const dealii::DoFHandler<3>             &dof_handler,
                        const dealii::AffineConstraints<double> &constraints,
                        const ElasticLaw                        &law,
                        const DampingParameters                 &damping,
                        const WeightFunction                    &weight)
      {
        if (matrix_free)
          return std::make_unique<MatrixFreeInternalForce>(
            mapping, dof_handler, constraints, law, damping, weight);
        return std::make_unique<InternalForce>(
          mapping, dof_handler, constraints, law, damping, weight);
      }
    } // namespace



    void
    FiniteElementRegion::declare_parameters(dealii::ParameterHandler &prm)
    {
      FEParameters::declare_parameters(prm);
    }



    FiniteElementRegion::FiniteElementRegion(dealii::ParameterHandler &prm,
                                             dealii::TimerOutput      &timer,
                                             const MPI_Comm            comm,
                                             const Subdomain *subdomain)
      : comm(comm)
      , timer(timer)
      , triangulation(comm)
      , mapping(1)
      , dof_handler(triangulation)
    {
      material.parse_parameters(prm);
      parameters.parse_parameters(prm);
      initial.parse_parameters(prm);
      // Coupled, the plasticity acts in the PD zone; the finite elements
      // around it are elastic with the same E and nu (said in the header).
      require(subdomain || material.model == "elastic" ||
                material.yield_strength > 1e299,
              "Material/Model",
              "the finite element side is elastic; plasticity (von Mises) is "
              "only available with Simulation/Model = pd or coupled (in the "
              "PD zone)");
      coupled = subdomain != nullptr;
      if (coupled)
        weight = subdomain->weight;
      make_mesh(prm, subdomain);

      const double node_spacing = h_min / parameters.degree;
      boundary.parse_parameters(prm, node_spacing);
      parameters.parse_tractions(prm, 0.5 * node_spacing);
      setup_boundary_conditions();
      setup_probes(coupled ? subdomain->probes :
                             Geometry::parse_probe_points(prm));

      law            = std::make_unique<ElasticLaw>(parameters.law,
                                         material.lame_lambda(),
                                         material.shear_modulus());
      internal_force = make_force_kernel(parameters.matrix_free,
                                         mapping,
                                         dof_handler,
                                         constraints,
                                         *law,
                                         damping_parameters(),
                                         weight);
    }



    DampingParameters
    FiniteElementRegion::damping_parameters() const
    {
      DampingParameters damping;
      damping.stiffness  = parameters.stiffness_damping;
      damping.linear     = parameters.bulk_viscosity_linear;
      damping.quadratic  = parameters.bulk_viscosity_quadratic;
      damping.density    = material.density;
      damping.wave_speed = material.dilatational_wave_speed();
      return damping;
    }



    void
    FiniteElementRegion::make_mesh(dealii::ParameterHandler &prm,
                                   const Subdomain          *subdomain)
    {
      scene.parse_parameters(prm);
      scene.set_zone(Geometry::Zone::fe);
      if (subdomain)
        {
          // A grid of its own over the same box, without the other
          // region's boxes (notches lie inside them).
          const dealii::BoundingBox<3> box = scene.get_box();
          scene.set_box(box.get_boundary_points().first,
                        box.get_boundary_points().second,
                        subdomain->subdivisions,
                        subdomain->removed);
        }
      try
        {
          scene.create_triangulation(triangulation);
        }
      catch (const InputError &e)
        {
          // GridIn's messages span several lines; the executable reports
          // one line per error.
          std::string text = e.what();
          std::replace(text.begin(), text.end(), '\n', ' ');
          text.erase(std::unique(text.begin(),
                                 text.end(),
                                 [](const char a, const char b) {
                                   return a == ' ' && b == ' ';
                                 }),
                     text.end());
          // Errors of other parameters (notches that remove every cell)
          // keep their name.
          const std::string prefix = "parameter 'Geometry/Mesh file': ";
          if (text.compare(0, 11, "parameter '") == 0 &&
              text.compare(0, prefix.size(), prefix) != 0)
            throw;
          if (text.compare(0, prefix.size(), prefix) == 0)
            text = text.substr(prefix.size());
          // deal.II's generic I/O explanation says nothing about meshes.
          const std::size_t io = text.find("An input/output error");
          if (io != std::string::npos)
            text = text.substr(0, io) +
                   "it does not parse in the format its extension names "
                   "(.msh Gmsh, .inp UCD or Abaqus, .vtk, ...)";
          throw InputError("Geometry/Mesh file", text);
        }

      if (subdomain)
        for (unsigned int r = 0; r < subdomain->n_refinements; ++r)
          {
            for (const auto &cell : triangulation.active_cell_iterators())
              if (cell->is_locally_owned() &&
                  subdomain->distance_to_removed(cell->center()) <
                    subdomain->refinement_distance + 0.5 * cell->diameter())
                cell->set_refine_flag();
            triangulation.execute_coarsening_and_refinement();
          }
      for (unsigned int r = 0; r < parameters.box_refinements; ++r)
        {
          unsigned int n_flagged = 0;
          for (const auto &cell : triangulation.active_cell_iterators())
            if (cell->is_locally_owned())
              for (const auto &b : parameters.refinement_boxes)
                if (b.point_inside(cell->center()))
                  {
                    cell->set_refine_flag();
                    ++n_flagged;
                    break;
                  }
          // Boxes beside the mesh would refine nothing without a word.
          if (r == 0 && !parameters.refinement_boxes.empty() &&
              dealii::Utilities::MPI::sum(n_flagged, comm) == 0)
            throw InputError("Finite elements/Refinement boxes",
                             "no box holds the centre of a cell of the mesh, "
                             "so nothing would be refined");
          triangulation.execute_coarsening_and_refinement();
        }

      const unsigned int p = parameters.degree;
      fe                   = std::make_unique<dealii::FESystem<3>>(
        dealii::FE_Q<3>(dealii::QGaussLobatto<1>(p + 1)), 3);
      dof_handler.distribute_dofs(*fe);
      locally_owned = dof_handler.locally_owned_dofs();
      dealii::DoFTools::extract_locally_relevant_dofs(dof_handler,
                                                      locally_relevant);
      constraints.clear();
      constraints.reinit(locally_relevant);
      dealii::DoFTools::make_hanging_node_constraints(dof_handler, constraints);
      constraints.close();

      displacement.reinit(locally_owned, locally_relevant, comm);
      velocity.reinit(displacement);
      force.reinit(displacement);
      mass.reinit(displacement);
      inverse_mass.reinit(displacement);
      traction_force.reinit(displacement);

      compute_lumped_mass(
        mapping, dof_handler, constraints, material.density, mass, weight);
      // A coupling adds the slaved nodes' mass before the first step.
      if (!coupled)
        invert_mass();

      // Reference positions and components of the locally relevant dofs.
      const auto &partitioner = displacement.get_partitioner();
      support_points.assign(partitioner->locally_owned_size() +
                              partitioner->n_ghost_indices(),
                            Point<3>());
      dof_component.assign(support_points.size(), 0);
      node_dofs.clear();
      std::vector<bool> node_seen(partitioner->locally_owned_size(), false);
      std::vector<global_dof_index> dofs(fe->n_dofs_per_cell());
      h_min = std::numeric_limits<double>::max();
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() || cell->is_ghost())
          {
            if (cell->is_locally_owned())
              h_min = std::min(h_min, cell->minimum_vertex_distance());
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              {
                const unsigned int l = partitioner->global_to_local(dofs[i]);
                support_points[l]    = mapping.transform_unit_to_real_cell(
                  cell, fe->unit_support_point(i));
                dof_component[l] = fe->system_to_component_index(i).first;
              }
            const unsigned int n_nodes = fe->base_element(0).n_dofs_per_cell();
            for (unsigned int j = 0; j < n_nodes; ++j)
              {
                std::array<unsigned int, 3> node;
                for (unsigned int c = 0; c < 3; ++c)
                  node[c] = partitioner->global_to_local(
                    dofs[fe->component_to_system_index(c, j)]);
                if (node[0] < node_seen.size() && !node_seen[node[0]])
                  {
                    node_seen[node[0]] = true;
                    node_dofs.push_back(node);
                  }
              }
          }
      h_min = dealii::Utilities::MPI::min(h_min, comm);
    }



    void
    FiniteElementRegion::invert_mass()
    {
      std::vector<std::uint8_t> constrained(mass.locally_owned_size());
      for (unsigned int i = 0; i < mass.locally_owned_size(); ++i)
        constrained[i] = constraints.is_constrained(
          mass.get_partitioner()->local_to_global(i));
      check_positive_masses(mass, constrained, dof_handler, comm);
      for (unsigned int i = 0; i < mass.locally_owned_size(); ++i)
        inverse_mass.local_element(i) =
          constrained[i] ? 0. : 1. / mass.local_element(i);
      mass.update_ghost_values();
    }



    void
    FiniteElementRegion::add_lumped_mass(const VectorType &extra)
    {
      mass.zero_out_ghost_values();
      for (unsigned int i = 0; i < mass.locally_owned_size(); ++i)
        mass.local_element(i) += extra.local_element(i);
      invert_mass();
    }



    void
    FiniteElementRegion::setup_boundary_conditions()
    {
      const auto        &partitioner = displacement.get_partitioner();
      const unsigned int n_owned     = partitioner->locally_owned_size();

      // The boundary ids the mesh has, on any rank.
      std::vector<unsigned int> local_ids;
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              local_ids.push_back(cell->face(f)->boundary_id());
      std::sort(local_ids.begin(), local_ids.end());
      local_ids.erase(std::unique(local_ids.begin(), local_ids.end()),
                      local_ids.end());
      const std::vector<unsigned int> ids =
        dealii::Utilities::MPI::compute_set_union(local_ids, comm);
      auto check_id = [&](const int id, const std::string &parameter) {
        if (std::find(ids.begin(), ids.end(), static_cast<unsigned int>(id)) ==
            ids.end())
          {
            std::ostringstream list;
            for (unsigned int k = 0; k < ids.size(); ++k)
              list << (k ? ", " : "") << ids[k];
            throw InputError(parameter,
                             "no boundary face has id " + std::to_string(id) +
                               " (the mesh has the ids " + list.str() + ")");
          }
      };

      std::vector<global_dof_index> dofs(fe->n_dofs_per_cell());
      prescribed.clear();
      for (unsigned int c = 0; c < boundary.conditions.size(); ++c)
        {
          const auto       &bc = boundary.conditions[c];
          const int         id = bc.boundary_id;
          std::vector<bool> selected(n_owned, false);
          if (id >= 0)
            {
              check_id(id, bc.name + "/Boundary id");
              // Ghost cells too: a dof owned here may lie on a face that
              // only a neighbour's cell has at the boundary.
              for (const auto &cell : dof_handler.active_cell_iterators())
                if (cell->is_locally_owned() || cell->is_ghost())
                  for (const unsigned int f : cell->face_indices())
                    if (cell->face(f)->at_boundary() &&
                        cell->face(f)->boundary_id() ==
                          static_cast<dealii::types::boundary_id>(id))
                      {
                        cell->get_dof_indices(dofs);
                        for (unsigned int i = 0; i < dofs.size(); ++i)
                          if (fe->has_support_on_face(i, f) &&
                              locally_owned.is_element(dofs[i]))
                            selected[partitioner->global_to_local(dofs[i])] =
                              true;
                      }
            }
          else
            for (unsigned int l = 0; l < n_owned; ++l)
              selected[l] = bc.region.contains(support_points[l]);

          TimeIntegration::PrescribedComponents components;
          components.is_displacement =
            bc.type == Geometry::BoundaryCondition::Type::displacement;
          components.function  = bc.function.get();
          unsigned int n_nodes = 0;
          for (unsigned int l = 0; l < n_owned; ++l)
            if (selected[l] &&
                !constraints.is_constrained(partitioner->local_to_global(l)))
              {
                n_nodes += (dof_component[l] == 0);
                if (bc.components[dof_component[l]])
                  components.add(l, dof_component[l], support_points[l]);
              }
          // A coupled scene checks both regions together.
          require(coupled || dealii::Utilities::MPI::sum(n_nodes, comm) > 0,
                  bc.name + (id >= 0 ? "/Boundary id" : "/Region"),
                  (id >= 0 ?
                     "the faces with boundary id " + std::to_string(id) :
                     "'" + bc.region.description() + "'") +
                    " contain no node of the finite element mesh");
          prescribed.push_back(std::move(components));
        }
      {
        std::vector<std::string> names;
        for (const auto &bc : boundary.conditions)
          names.push_back(bc.name);
        TimeIntegration::check_no_overlap(prescribed, names, n_owned, comm);
      }
      prescribed_component =
        TimeIntegration::prescribed_mask(prescribed, n_owned);

      has_tractions = !parameters.tractions.empty();
      for (const auto &t : parameters.tractions)
        if (t.boundary_id >= 0)
          check_id(t.boundary_id, t.name + "/Boundary id");
        else
          {
            // A Region that holds no boundary face would load nothing.
            unsigned int n_faces = 0;
            for (const auto &cell : dof_handler.active_cell_iterators())
              if (cell->is_locally_owned())
                for (const unsigned int f : cell->face_indices())
                  n_faces += cell->face(f)->at_boundary() &&
                             t.loads(cell->face(f)->boundary_id(),
                                     cell->face(f)->center());
            if (dealii::Utilities::MPI::sum(n_faces, comm) == 0)
              throw InputError(t.name + "/Region",
                               "holds the centre of no boundary face of the "
                               "finite element mesh, so the traction would "
                               "load nothing");
          }
    }



    void
    FiniteElementRegion::setup_probes(const std::vector<Point<3>> &points)
    {
      probes.clear();
      for (const Point<3> &p : points)
        {
          Probe probe;
          probe.point = p;
          // Of all locally owned cells that contain the point, the one with
          // the smallest CellId: the choice is the same on any partition,
          // so the gradient (discontinuous across faces) is too. "Contain"
          // to a millionth of the cell: a point on the surface computed
          // with round-off (0.254000000001 for 0.254) is in the body.
          constexpr double inside = 1e-6;
          bool             found  = false;
          dealii::CellId   best_id;
          for (const auto &cell : dof_handler.active_cell_iterators())
            if (cell->is_locally_owned())
              {
                const double tol  = inside * cell->diameter();
                const auto   box  = cell->bounding_box();
                bool         near = true;
                for (unsigned int d = 0; d < 3; ++d)
                  near = near && p[d] >= box.lower_bound(d) - tol &&
                         p[d] <= box.upper_bound(d) + tol;
                if (!near)
                  continue;
                try
                  {
                    const Point<3> unit =
                      mapping.transform_real_to_unit_cell(cell, p);
                    if (dealii::GeometryInfo<3>::is_inside_unit_cell(unit,
                                                                     inside) &&
                        (!found || cell->id() < best_id))
                      {
                        found      = true;
                        best_id    = cell->id();
                        probe.cell = cell;
                        probe.unit_point =
                          dealii::GeometryInfo<3>::project_to_unit_cell(unit);
                      }
                  }
                catch (const dealii::Mapping<3>::ExcTransformationFailed &)
                  {}
              }
          const std::vector<std::string> all =
            dealii::Utilities::MPI::all_gather(comm,
                                               found ? best_id.to_string() :
                                                       std::string());
          int owner = -1;
          for (unsigned int r = 0; r < all.size(); ++r)
            if (!all[r].empty() && (owner < 0 || dealii::CellId(all[r]) <
                                                   dealii::CellId(all[owner])))
              owner = r;
          if (owner < 0)
            {
              std::ostringstream msg;
              msg << "the point (" << std::setprecision(15) << p
                  << ") lies outside the finite element mesh (by more "
                     "than a millionth of a cell)";
              throw InputError("Probes/Points", msg.str());
            }
          probe.owner = static_cast<unsigned int>(owner) ==
                        dealii::Utilities::MPI::this_mpi_process(comm);
          if (probe.owner)
            {
              const dealii::Quadrature<3> at(
                std::vector<Point<3>>{probe.unit_point});
              dealii::FEValues<3> fe_values(mapping,
                                            *fe,
                                            at,
                                            dealii::update_values |
                                              dealii::update_gradients);
              fe_values.reinit(probe.cell);
              const unsigned int n_dofs = fe->n_dofs_per_cell();
              probe.dofs.resize(n_dofs);
              probe.cell->get_dof_indices(probe.dofs);
              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  const unsigned int c = fe->system_to_component_index(i).first;
                  probe.component.push_back(c);
                  probe.shape_value.push_back(
                    fe_values.shape_value_component(i, 0, c));
                  probe.shape_gradient.push_back(
                    fe_values.shape_grad_component(i, 0, c));
                }
            }
          probes.push_back(probe);
        }
    }



    std::string
    FiniteElementRegion::size_summary() const
    {
      std::ostringstream out;
      out << "  finite element cells   "
          << triangulation.n_global_active_cells() << " ("
          << triangulation.n_global_levels() - 1 << " levels of refinement, "
          << constraints.n_constraints()
          << " hanging-node constraints on rank 0)\n"
          << "  finite element         FESystem(FE_Q(" << parameters.degree
          << "), 3), " << dof_handler.n_dofs() << " degrees of freedom\n"
          << "  material law           "
          << (parameters.law == FEParameters::Law::linear_elastic ?
                "linear elastic" :
                "St Venant-Kirchhoff")
          << (material.model != "elastic" ?
                " (plasticity in the PD zone only)" :
                "")
          << ", E = " << material.youngs_modulus
          << " Pa, nu = " << material.poissons_ratio
          << ", rho = " << material.density << " kg/m^3\n"
          << "  smallest cell edge     " << h_min << " m\n"
          << "  damping                "
          << (damping_parameters().active() ? "on" : "off") << "\n";
      return out.str();
    }



    double
    FiniteElementRegion::element_time_step() const
    {
      return h_min / (material.dilatational_wave_speed() *
                      element_frequency_factor(parameters.degree));
    }



    double
    FiniteElementRegion::stable_time_step(dealii::ConditionalOStream &out) const
    {
      dealii::TimerOutput::Scope scope(timer, "fe: stable step");
      const double               c_d     = material.dilatational_wave_speed();
      const double               element = element_time_step();

      // The largest eigenvalue of M^-1 K of the actual mesh (linearised at
      // the reference state, prescribed dofs fixed): dt = 2 / omega_max is
      // the step at which the central difference becomes unstable. Lanczos
      // on the symmetric M^-1/2 K M^-1/2 over the free dofs; its largest
      // Ritz value plus the residual errs on the safe (small dt) side.
      // The run's kernel when it is that of K (linear and undamped), else
      // one of the same kind (the cell loop is the faster for Q1).
      const ElasticLaw             linear(FEParameters::Law::linear_elastic,
                              material.lame_lambda(),
                              material.shear_modulus());
      std::unique_ptr<ForceKernel> own_kernel;
      if (parameters.law != FEParameters::Law::linear_elastic ||
          damping_parameters().active())
        own_kernel = make_force_kernel(parameters.matrix_free,
                                       mapping,
                                       dof_handler,
                                       constraints,
                                       linear,
                                       DampingParameters(),
                                       weight);
      const ForceKernel &stiffness = own_kernel ? *own_kernel : *internal_force;
      VectorType         x(displacement), Kx(displacement);
      std::vector<unsigned int> free_dofs;
      std::vector<double>       scale, start; // M^-1/2; M^1/2 of the noise
      for (unsigned int l = 0; l < x.locally_owned_size(); ++l)
        if (!prescribed_component[l] && inverse_mass.local_element(l) > 0)
          {
            free_dofs.push_back(l);
            scale.push_back(std::sqrt(inverse_mass.local_element(l)));
            start.push_back(
              position_noise(support_points[l], dof_component[l]) /
              scale.back());
          }
      const auto apply = [&](const std::vector<double> &z,
                             std::vector<double>       &out) {
        x = 0;
        for (unsigned int i = 0; i < free_dofs.size(); ++i)
          x.local_element(free_dofs[i]) = scale[i] * z[i];
        constraints.distribute(x);
        x.update_ghost_values();
        stiffness.compute(x, x, Kx); // Kx = -K x
        x.zero_out_ghost_values();
        for (unsigned int i = 0; i < free_dofs.size(); ++i)
          out[i] = -scale[i] * Kx.local_element(free_dofs[i]);
      };
      const EigenvalueEstimate omega2 =
        largest_eigenvalue(apply, start, comm, 1e-3, 100);
      // Every dof prescribed: no dynamics of its own to limit the step.
      const double global = omega2.upper() > 0 ?
                              2. / std::sqrt(omega2.upper()) :
                              std::numeric_limits<double>::max();
      out << "  wave speed             " << c_d
          << " m/s (dilatational, sqrt((lambda + 2 mu) / rho))\n"
          << "  stable step, element   " << element
          << " s (h_min / (c_d k(p)), k(" << parameters.degree
          << ") = " << element_frequency_factor(parameters.degree) << ")\n"
          << "  stable step, mesh      " << global
          << " s (2 / omega_max of M^-1 K, " << omega2.iterations
          << " Lanczos steps, omega_max^2 = " << omega2.ritz_value << " + "
          << omega2.residual
          << (omega2.converged ? "" : ", not converged: the bound is loose")
          << "; used)\n";
      return global;
    }



    double
    FiniteElementRegion::wave_speed() const
    {
      return material.dilatational_wave_speed();
    }



    TimeIntegration::StateView
    FiniteElementRegion::state()
    {
      TimeIntegration::StateView s;
      s.n            = displacement.locally_owned_size();
      s.displacement = displacement.begin();
      s.velocity     = velocity.begin();
      s.force        = force.begin();
      s.mass         = mass.begin();
      s.inverse_mass = inverse_mass.begin();
      s.body_acceleration =
        body_acceleration.empty() ? nullptr : body_acceleration.data();
      s.applied_force   = has_tractions ? traction_force.begin() : nullptr;
      s.prescribed      = prescribed_component.data();
      s.n_nodes         = node_dofs.size();
      s.node_components = node_dofs.data();
      return s;
    }



    void
    FiniteElementRegion::set_initial_conditions()
    {
      const unsigned int n_owned = displacement.locally_owned_size();
      for (unsigned int l = 0; l < n_owned; ++l)
        {
          displacement.local_element(l) = evaluate(*initial.displacement,
                                                   support_points[l],
                                                   dof_component[l],
                                                   0);
          velocity.local_element(l) =
            evaluate(*initial.velocity, support_points[l], dof_component[l], 0);
        }
    }



    void
    FiniteElementRegion::evaluate_body_force(const double t)
    {
      if (!initial.has_body_force)
        return;
      const unsigned int n_owned = displacement.locally_owned_size();
      body_acceleration.assign(n_owned, 0.);
      for (unsigned int l = 0; l < n_owned; ++l)
        if (inverse_mass.local_element(l) > 0)
          body_acceleration[l] = evaluate(*initial.body_acceleration,
                                          support_points[l],
                                          dof_component[l],
                                          t);
    }



    void
    FiniteElementRegion::update_configuration()
    {
      energy_current = false;
      // Hanging nodes follow their masters.
      constraints.distribute(displacement);
      constraints.distribute(velocity);
      displacement.update_ghost_values();
      velocity.update_ghost_values();
    }



    void
    FiniteElementRegion::initialize_forces()
    {
      Base::collectively(comm, [&]() { check_orientation(); });
      compute_forces(0);
    }



    void
    FiniteElementRegion::check_orientation() const
    {
      // The laws would go on through an inverted configuration, the linear
      // one without a sign of it: det F must be positive where the
      // quadrature looks.
      if (displacement.linfty_norm() == 0)
        return;
      const dealii::QGauss<3>                  quadrature(fe->degree + 1);
      dealii::FEValues<3>                      fe_values(mapping,
                                    *fe,
                                    quadrature,
                                    dealii::update_gradients |
                                      dealii::update_quadrature_points);
      std::vector<dealii::Tensor<2, 3>>        grad_u(quadrature.size());
      const dealii::FEValuesExtractors::Vector u(0);
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values[u].get_function_gradients(displacement, grad_u);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              if (dealii::determinant(dealii::unit_symmetric_tensor<3>() +
                                      grad_u[q]) <= 0)
                {
                  std::ostringstream where;
                  where << "the initial displacement inverts the material "
                           "(det F <= 0) at ("
                        << fe_values.quadrature_point(q) << ")";
                  throw InputError("Initial conditions/Displacement",
                                   where.str());
                }
          }
    }



    void
    FiniteElementRegion::compute_forces(const double t)
    {
      time_of_forces = t;
      {
        dealii::TimerOutput::Scope scope(timer, "fe: internal forces");
        // Both kernels give the energy on the way when it is asked for
        // (output steps, the energy check).
        double *energy = energy_requested ? &local_strain_energy : nullptr;
        internal_force->compute(displacement, velocity, force, energy);
        energy_current   = energy_requested;
        energy_requested = false;
      }
      if (has_tractions)
        {
          dealii::TimerOutput::Scope scope(timer, "fe: tractions");
          add_tractions(t);
        }
    }



    void
    FiniteElementRegion::add_tractions(const double t)
    {
      const dealii::QGauss<2>       quadrature(fe->degree + 1);
      dealii::FEFaceValues<3>       fe_face(mapping,
                                      *fe,
                                      quadrature,
                                      dealii::update_values |
                                        dealii::update_quadrature_points |
                                        dealii::update_JxW_values);
      const unsigned int            n_dofs = fe->n_dofs_per_cell();
      std::vector<global_dof_index> dofs(n_dofs);
      dealii::Vector<double>        cell_f(n_dofs);
      traction_force = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              for (const auto &tr : parameters.tractions)
                {
                  if (!tr.loads(cell->face(f)->boundary_id(),
                                cell->face(f)->center()))
                    continue;
                  fe_face.reinit(cell, f);
                  cell_f = 0;
                  for (unsigned int q = 0; q < quadrature.size(); ++q)
                    {
                      Tensor<1, 3> value;
                      for (unsigned int d = 0; d < 3; ++d)
                        value[d] = evaluate(*tr.function,
                                            fe_face.quadrature_point(q),
                                            d,
                                            t);
                      for (unsigned int i = 0; i < n_dofs; ++i)
                        cell_f[i] +=
                          fe_face.shape_value(i, q) *
                          value[fe->system_to_component_index(i).first] *
                          fe_face.JxW(q);
                    }
                  cell->get_dof_indices(dofs);
                  constraints.distribute_local_to_global(cell_f,
                                                         dofs,
                                                         traction_force);
                }
      traction_force.compress(dealii::VectorOperation::add);
      force += traction_force;
    }



    std::vector<TimeIntegration::ProbeSample>
    FiniteElementRegion::probe_samples() const
    {
      const unsigned int  n_values = 19;
      std::vector<double> local(probes.size() * n_values, 0.);
      for (unsigned int p = 0; p < probes.size(); ++p)
        if (probes[p].owner)
          {
            // The sums of FEValues::get_function_values/gradients, in its
            // order, with the shape functions stored at set-up.
            const Probe              &probe = probes[p];
            std::vector<Tensor<1, 3>> u(1), v(1);
            std::vector<Tensor<2, 3>> H(1);
            for (unsigned int i = 0; i < probe.dofs.size(); ++i)
              {
                const unsigned int c  = probe.component[i];
                const double       ui = displacement(probe.dofs[i]);
                const double       vi = velocity(probe.dofs[i]);
                if (ui != 0)
                  {
                    u[0][c] += ui * probe.shape_value[i];
                    H[0][c] += ui * probe.shape_gradient[i];
                  }
                if (vi != 0)
                  v[0][c] += vi * probe.shape_value[i];
              }
            const SymmetricTensor<2, 3> sigma = law->cauchy_stress(H[0]);
            const SymmetricTensor<2, 3> E =
              dealii::symmetrize(H[0] + 0.5 * dealii::transpose(H[0]) * H[0]);
            double *out = &local[p * n_values];
            for (unsigned int d = 0; d < 3; ++d)
              {
                out[d]     = u[0][d];
                out[3 + d] = v[0][d];
              }
            for (unsigned int k = 0; k < 6; ++k)
              {
                const auto [i, j] = Materials::symmetric_entries[k];
                out[6 + k]        = sigma[i][j];
                out[12 + k]       = E[i][j];
              }
            out[18] = Materials::von_mises_stress(sigma);
          }
      std::vector<double> global(local.size());
      dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(local),
                                  comm,
                                  dealii::ArrayView<double>(global));
      std::vector<TimeIntegration::ProbeSample> samples(probes.size());
      for (unsigned int p = 0; p < probes.size(); ++p)
        {
          const double *in    = &global[p * n_values];
          samples[p].position = probes[p].point;
          for (unsigned int d = 0; d < 3; ++d)
            {
              samples[p].displacement[d] = in[d];
              samples[p].velocity[d]     = in[3 + d];
            }
          for (unsigned int k = 0; k < 6; ++k)
            {
              {
                const auto [i, j]       = Materials::symmetric_entries[k];
                samples[p].stress[i][j] = in[6 + k];
                samples[p].strain[i][j] = in[12 + k];
              }
            }
          samples[p].von_mises = in[18];
        }
      return samples;
    }



    TimeIntegration::DamageStatistics
    FiniteElementRegion::damage_statistics()
    {
      if (coupled && material.model != "elastic" && !yield_warning_given)
        {
          const auto   local   = internal_force->max_von_mises(displacement);
          const double largest = dealii::Utilities::MPI::max(local.first, comm);
          if (largest > material.yield_strength)
            {
              yield_warning_given = true;
              // The place reported is that of the lowest rank with it.
              const unsigned int rank =
                dealii::Utilities::MPI::this_mpi_process(comm);
              const unsigned int from = dealii::Utilities::MPI::min(
                local.first == largest ? rank :
                                         dealii::numbers::invalid_unsigned_int,
                comm);
              Point<3> where;
              for (unsigned int d = 0; d < 3; ++d)
                where[d] = dealii::Utilities::MPI::sum(
                  rank == from ? local.second[d] : 0., comm);
              if (rank == 0)
                std::cout << "Warning: at t = " << time_of_forces
                          << " s the von Mises stress of the finite elements "
                             "where they carry most of the energy ("
                          << largest << " Pa) exceeds the yield strength ("
                          << material.yield_strength << " Pa) near (" << where
                          << "); they are elastic and cannot yield: extend "
                             "Coupling/PD zone over the plastic region."
                          << std::endl;
            }
        }
      return {};
    }



    double
    FiniteElementRegion::strain_energy() const
    {
      if (energy_current)
        return dealii::Utilities::MPI::sum(local_strain_energy, comm);
      return internal_force->strain_energy(displacement);
    }



    void
    FiniteElementRegion::field_frame(TimeIntegration::FieldFrame &frame) const
    {
      // Built at the first frame: runs without fields do not pay for it.
      if (!frame_builder)
        frame_builder = std::make_unique<FieldFrameBuilder>(
          dof_handler,
          displacement,
          support_points,
          weight,
          dealii::Utilities::MPI::this_mpi_process(comm));
      frame_builder->build(*law, displacement, velocity, frame);
    }



    std::string
    FiniteElementRegion::describe_node(const unsigned int k) const
    {
      const unsigned int l = node_dofs[k][0];
      std::ostringstream out;
      out << "node of dof "
          << displacement.get_partitioner()->local_to_global(l) << " at ("
          << support_points[l] << ")";
      return out.str();
    }



    void
    FiniteElementRegion::save_state(Base::ArchiveWriter &out) const
    {
      const unsigned int n = displacement.locally_owned_size();
      out.tag("fe");
      out.write<std::uint64_t>(dof_handler.n_dofs());
      out.write<std::uint64_t>(n == 0 ? 0 : locally_owned.nth_index_in_set(0));
      out.write<std::uint64_t>(n);
      for (const VectorType *v : {&displacement, &velocity, &force})
        out.write_bytes(v->begin(), n * sizeof(double));
      if (has_tractions)
        out.write_bytes(traction_force.begin(), n * sizeof(double));
      out.write(local_external_work);
      out.write(time_of_forces);
      out.write<std::uint8_t>(yield_warning_given);
    }



    void
    FiniteElementRegion::load_state(
      const TimeIntegration::CheckpointSource &source)
    {
      const unsigned int n = displacement.locally_owned_size();
      Base::collectively(comm, [&]() {
        if (source.same_partition_writer < 0)
          throw std::runtime_error(
            "the checkpoint was written by " +
            std::to_string(source.n_writers) +
            (source.n_writers == 1 ? " process" : " processes") +
            "; a scene with finite elements resumes on as many "
            "(the DoF numbering is that of the partition)");
        Base::ArchiveReader in = source.open(source.same_partition_writer);
        in.tag("fe");
        const auto n_dofs = in.get<std::uint64_t>();
        const auto first  = in.get<std::uint64_t>();
        const auto n_read = in.get<std::uint64_t>();
        if (n_dofs != dof_handler.n_dofs() || n_read != n ||
            first != (n == 0 ? 0 : locally_owned.nth_index_in_set(0)))
          throw std::runtime_error(
            "the checkpoint's finite element part (" + std::to_string(n_dofs) +
            " DoFs) does not match this scene's mesh (" +
            std::to_string(dof_handler.n_dofs()) + " DoFs)");
        for (VectorType *v : {&displacement, &velocity, &force})
          in.read_bytes(v->begin(), n * sizeof(double));
        if (has_tractions)
          in.read_bytes(traction_force.begin(), n * sizeof(double));
        local_external_work = in.get<double>();
        time_of_forces      = in.get<double>();
        yield_warning_given = in.get<std::uint8_t>() != 0;
      });
      energy_current   = false;
      energy_requested = false;
    }
  } // namespace FEM
} // namespace perideal
