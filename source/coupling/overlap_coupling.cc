#include <perideal/base/input_error.h>
#include <perideal/coupling/overlap_coupling.h>
#include <perideal/fem/lumped_mass.h>
#include <perideal/geometry/probe_points.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/pd/lattice_nodes.h>
#include <perideal/pd/pd_parameters.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parallel.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/vector.h>

#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace perideal
{
  namespace Coupling
  {
    namespace
    {
      /**
       * The lumped mass that a slaved node of mass @p m gives the dofs of
       * its cell, whose shape values there are @p N: the row sums N_k m of
       * N^T m N where every N_k >= 0 (Q1 always), else the shares
       * |N_k| / sum_j |N_j| of m (j over the dofs of k's component). Q2 and
       * higher shape values are negative at some points of a cell, and the row
       * sums then made masses negative where the finite elements' own weight is
       * small (near the PD side of the overlap). Either way the dofs of a
       * component get m. The forces keep the shape values themselves (virtual
       * work).
       */
      void
      lump_slaved_mass(const double                     *N,
                       const std::vector<unsigned char> &component,
                       const double                      m,
                       dealii::Vector<double>           &cell_mass)
      {
        std::array<double, 3> sum      = {{0, 0, 0}};
        bool                  negative = false;
        const unsigned int    n        = cell_mass.size();
        for (unsigned int k = 0; k < n; ++k)
          {
            sum[component[k]] += std::abs(N[k]);
            negative = negative || N[k] < 0;
          }
        for (unsigned int k = 0; k < n; ++k)
          cell_mass[k] =
            negative ? std::abs(N[k]) / sum[component[k]] * m : N[k] * m;
      }
    } // namespace



    void
    OverlapCoupling::declare_parameters(dealii::ParameterHandler &prm)
    {
      CouplingParameters::declare_parameters(prm);
    }



    OverlapCoupling::OverlapCoupling(dealii::ParameterHandler &prm,
                                     dealii::TimerOutput      &timer,
                                     const MPI_Comm            comm)
      : timer(timer)
      , comm(comm)
    {
      scene.parse_parameters(prm);
      PD::PDParameters pd_parameters;
      pd_parameters.parse_parameters(prm);
      Materials::MaterialParameters material;
      material.parse_parameters(prm);
      density = material.density;

      // The lattice spacing of the scene's box, as the nodes will have it.
      const dealii::BoundingBox<3> body   = scene.get_box();
      double                       volume = 1;
      for (unsigned int d = 0; d < 3; ++d)
        volume *= body.side_length(d) / (scene.get_subdivisions()[d]
                                         << scene.get_global_refinements());
      horizon = pd_parameters.horizon_for_spacing(std::cbrt(volume));
      parameters.parse_parameters(prm, scene, horizon);
      weight =
        std::make_unique<BlendingWeight>(parameters.pd_zone,
                                         parameters.overlap_horizons * horizon,
                                         parameters.profile);

      const BlendingWeight &alpha = *weight;
      fe_part.subdivisions        = parameters.fe_subdivisions;
      fe_part.removed             = parameters.pd_zone;
      fe_part.distance_to_removed = [&alpha](const dealii::Point<3> &x) {
        return alpha.distance_to_zone(x);
      };
      fe_part.n_refinements       = parameters.fe_refinements;
      fe_part.refinement_distance = (parameters.overlap_horizons + 2) * horizon;
      fe_part.weight              = [&alpha](const dealii::Point<3> &x) {
        return 1. - alpha.value(x);
      };
      for (const dealii::Point<3> &p : Geometry::parse_probe_points(prm))
        {
          probe_is_pd.push_back(alpha.distance_to_zone(p) == 0);
          (probe_is_pd.back() ? pd_part.probes : fe_part.probes).push_back(p);
        }
    }



    const PD::Subdomain &
    OverlapCoupling::pd_subdomain(const FEM::FiniteElementRegion &fe_region)
    {
      // The cells of the part only: within the blending width and a
      // horizon of the zone (the ghost layer's nodes follow the finite
      // elements).
      const double width = weight->get_width();
      pd_part.cells      = PD::scene_cells(
        scene,
        [&](const dealii::Point<3> &x) {
          return weight->distance_to_zone(x) < width + horizon;
        },
        pd_part.global_id);
      const std::vector<dealii::Point<3>> &centre  = pd_part.cells.centre;
      const std::size_t                    n_cells = centre.size();
      pd_part.weight.resize(n_cells);
      pd_part.slaved.resize(n_cells);
      pd_part.owner.assign(n_cells, -1);

      // The part's cells on a grid of lattice indices over the box they
      // fill, to find the nodes inside a finite element cell without a
      // search.
      const dealii::BoundingBox<3> body = scene.get_box();
      unsigned int                 n[3];
      double                       h[3];
      for (unsigned int d = 0; d < 3; ++d)
        {
          n[d] = scene.get_subdivisions()[d] << scene.get_global_refinements();
          h[d] = body.side_length(d) / n[d];
        }
      const dealii::Point<3> lo = body.get_boundary_points().first;
      auto lattice_index = [&](const dealii::Point<3> &x, const unsigned e) {
        return static_cast<int>(std::floor((x[e] - lo[e]) / h[e]));
      };
      int box_lo[3] = {0, 0, 0}, box_n[3] = {0, 0, 0};
      for (unsigned int e = 0; e < 3 && n_cells > 0; ++e)
        {
          int first = std::numeric_limits<int>::max(), last = 0;
          for (const dealii::Point<3> &x : centre)
            {
              first = std::min(first, lattice_index(x, e));
              last  = std::max(last, lattice_index(x, e));
            }
          box_lo[e] = first;
          box_n[e]  = last - first + 1;
        }
      std::vector<int> grid(static_cast<std::size_t>(box_n[0]) * box_n[1] *
                              box_n[2],
                            -1);
      auto             grid_entry = [&](const int i, const int j, const int k) {
        return (static_cast<std::size_t>(i - box_lo[0]) * box_n[1] +
                (j - box_lo[1])) *
                 box_n[2] +
               (k - box_lo[2]);
      };
      for (std::size_t c = 0; c < n_cells; ++c)
        {
          const dealii::Point<3> &x = centre[c];
          const double            d = weight->distance_to_zone(x);
          pd_part.weight[c]         = weight->value(x);
          pd_part.slaved[c]         = d > 0;
          grid[grid_entry(
            lattice_index(x, 0), lattice_index(x, 1), lattice_index(x, 2))] = c;
        }

      // Claim the slaved nodes inside the locally owned cells; a node on a
      // face between two processes' cells goes to the lower rank.
      const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
      const unsigned int n_ranks =
        dealii::Utilities::MPI::n_mpi_processes(comm);
      std::vector<unsigned int> claim(n_cells, n_ranks);
      fe_cell_of.assign(n_cells, {-1, -1});
      for (const auto &cell :
           fe_region.get_triangulation().active_cell_iterators())
        if (cell->is_locally_owned())
          {
            const dealii::BoundingBox<3> box = cell->bounding_box();
            int                          first[3], last[3];
            for (unsigned int e = 0; e < 3; ++e)
              {
                const double eps = 1e-9;
                first[e] =
                  std::max(box_lo[e],
                           static_cast<int>(std::ceil(
                             (box.lower_bound(e) - lo[e]) / h[e] - 0.5 - eps)));
                last[e] =
                  std::min(box_lo[e] + box_n[e] - 1,
                           static_cast<int>(std::floor(
                             (box.upper_bound(e) - lo[e]) / h[e] - 0.5 + eps)));
              }
            for (int i = first[0]; i <= last[0]; ++i)
              for (int j = first[1]; j <= last[1]; ++j)
                for (int k = first[2]; k <= last[2]; ++k)
                  {
                    const int c = grid[grid_entry(i, j, k)];
                    if (c >= 0 && pd_part.slaved[c] && claim[c] == n_ranks)
                      {
                        claim[c]      = rank;
                        fe_cell_of[c] = {cell->level(), cell->index()};
                      }
                  }
          }
      std::vector<unsigned int> owner(n_cells);
      dealii::Utilities::MPI::min(claim, comm, owner);
      for (std::size_t c = 0; c < n_cells; ++c)
        if (pd_part.slaved[c])
          {
            AssertThrow(owner[c] < n_ranks,
                        dealii::ExcMessage(
                          "a slaved peridynamic node lies in no finite "
                          "element cell"));
            pd_part.owner[c] = owner[c];
          }
      return pd_part;
    }



    void
    OverlapCoupling::connect(PD::PeridynamicRegion    &pd_region,
                             FEM::FiniteElementRegion &fe_region)
    {
      pd                                          = &pd_region;
      fe                                          = &fe_region;
      const dealii::DoFHandler<3>    &dof_handler = fe->get_dof_handler();
      const dealii::FiniteElement<3> &element     = dof_handler.get_fe();
      const auto        &partitioner = fe->get_displacement().get_partitioner();
      const PD::NodeSet &nodes       = pd->get_model().get_nodes();

      slaved      = pd->slaved_nodes();
      n_cell_dofs = element.n_dofs_per_cell();
      shape_value.resize(slaved.size() * n_cell_dofs);
      local_dof.resize(slaved.size() * n_cell_dofs);
      transfer_offset.assign(1, 0);
      transfer_dof.clear();
      transfer_factor.clear();
      transfer_component.clear();
      const auto &constraints = fe->get_constraints();
      component.resize(n_cell_dofs);
      for (unsigned int k = 0; k < n_cell_dofs; ++k)
        component[k] = element.system_to_component_index(k).first;

      FEM::VectorType extra_mass;
      extra_mass.reinit(fe->get_displacement());
      std::vector<dealii::types::global_dof_index> dofs(n_cell_dofs);
      dealii::Vector<double>                       cell_mass(n_cell_dofs);
      for (unsigned int s = 0; s < slaved.size(); ++s)
        {
          const unsigned int i = slaved[s];
          const auto [level, index] =
            fe_cell_of[pd_part.index_of(nodes.global_id[i])];
          AssertThrow(level >= 0,
                      dealii::ExcMessage("a slaved node is owned by a "
                                         "process that does not own its "
                                         "finite element cell"));
          const dealii::DoFHandler<3>::active_cell_iterator cell(
            &fe->get_triangulation(), level, index, &dof_handler);
          const dealii::Point<3> unit =
            fe->get_mapping().transform_real_to_unit_cell(
              cell, nodes.reference_position[i]);
          cell->get_dof_indices(dofs);
          const double m =
            pd->get_model().weight[i] * density * nodes.volume[i];
          for (unsigned int k = 0; k < n_cell_dofs; ++k)
            {
              const unsigned int e = s * n_cell_dofs + k;
              shape_value[e]       = element.shape_value(k, unit);
              local_dof[e]         = partitioner->global_to_local(dofs[k]);
              // What distribute_local_to_global() does with this entry.
              auto add = [&](const dealii::types::global_dof_index g,
                             const double                          factor) {
                transfer_dof.push_back(partitioner->global_to_local(g));
                transfer_factor.push_back(factor);
                transfer_component.push_back(component[k]);
              };
              if (constraints.is_constrained(dofs[k]))
                for (const auto &[g, w] :
                     *constraints.get_constraint_entries(dofs[k]))
                  add(g, w * shape_value[e]);
              else
                add(dofs[k], shape_value[e]);
            }
          transfer_offset.push_back(transfer_dof.size());
          lump_slaved_mass(&shape_value[s * n_cell_dofs],
                           component,
                           m,
                           cell_mass);
          FEM::add_lumped_masses(constraints, cell_mass, dofs, extra_mass);
        }
      extra_mass.compress(dealii::VectorOperation::add);
      fe->add_lumped_mass(extra_mass);
    }



    const TimeIntegration::Region &
    OverlapCoupling::source() const
    {
      return *fe;
    }



    void
    OverlapCoupling::impose_motion()
    {
      dealii::TimerOutput::Scope scope(timer, "coupling: interpolation");
      const FEM::VectorType     &u     = fe->get_displacement();
      const FEM::VectorType     &v     = fe->get_velocity();
      PD::CorrespondenceModel   &model = pd->get_model();
      // Each slaved node is written by one task: no two write alike.
      auto nodes = [&](const unsigned int begin, const unsigned int end) {
        for (unsigned int s = begin; s < end; ++s)
          {
            double             us[3] = {0, 0, 0}, vs[3] = {0, 0, 0};
            const unsigned int e0 = s * n_cell_dofs;
            for (unsigned int k = 0; k < n_cell_dofs; ++k)
              {
                const double N = shape_value[e0 + k];
                us[component[k]] += N * u.local_element(local_dof[e0 + k]);
                vs[component[k]] += N * v.local_element(local_dof[e0 + k]);
              }
            for (unsigned int d = 0; d < 3; ++d)
              {
                model.displacement[slaved[s]][d] = us[d];
                model.velocity[slaved[s]][d]     = vs[d];
              }
          }
      };
      dealii::parallel::apply_to_subranges(
        0u, static_cast<unsigned int>(slaved.size()), nodes, 512);
    }



    void
    OverlapCoupling::transfer_forces()
    {
      dealii::TimerOutput::Scope scope(timer, "coupling: force transfer");
      FEM::VectorType           &force = fe->get_force();
      const std::vector<double> &f     = pd->nodal_force();
      // f_a += sum_i N_a(X_i) f_i, condensed (see connect()).
      for (unsigned int s = 0; s < slaved.size(); ++s)
        {
          const double *fs = &f[3 * slaved[s]];
          for (unsigned int e = transfer_offset[s]; e < transfer_offset[s + 1];
               ++e)
            force.local_element(transfer_dof[e]) +=
              transfer_factor[e] * fs[transfer_component[e]];
        }
      force.compress(dealii::VectorOperation::add);
    }



    std::string
    OverlapCoupling::size_summary() const
    {
      std::ostringstream  out;
      const unsigned long n_slaved =
        dealii::Utilities::MPI::sum(static_cast<unsigned long>(slaved.size()),
                                    comm);
      out << "  coupling               energy-based blending, "
          << parameters.overlap_horizons << " horizons of overlap ("
          << weight->get_width() << " m), "
          << (parameters.profile == Profile::linear ? "linear" :
              parameters.profile == Profile::cubic  ? "cubic" :
                                                      "quintic")
          << " profile\n"
          << "  slaved nodes           " << n_slaved
          << " (overlap and ghost layer)\n";
      return out.str();
    }
  } // namespace Coupling
} // namespace perideal
