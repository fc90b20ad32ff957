#include <perideal/base/collective_error.h>
#include <perideal/base/huge_pages.h>
#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/geometry/probe_points.h>
#include <perideal/materials/stress_measures.h>
#include <perideal/pd/lattice_nodes.h>
#include <perideal/pd/pd_region.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parallel.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace perideal
{
  namespace PD
  {
    using dealii::Point;
    using dealii::SymmetricTensor;
    using dealii::Tensor;

    static_assert(sizeof(Tensor<1, 3>) == 3 * sizeof(double),
                  "the state view reads node vectors as three doubles");

    void
    PeridynamicRegion::declare_parameters(dealii::ParameterHandler &prm)
    {
      PDParameters::declare_parameters(prm);
      Damage::BondFailure::declare_parameters(prm);
    }



    PeridynamicRegion::PeridynamicRegion(dealii::ParameterHandler &prm,
                                         dealii::TimerOutput      &timer,
                                         const MPI_Comm            comm,
                                         const Subdomain          *subdomain)
      : timer(timer)
      , comm(comm)
      , coupled(subdomain != nullptr)
    {
      scene.parse_parameters(prm);
      scene.set_zone(Geometry::Zone::pd);
      material.parse_parameters(prm);
      pd_parameters.parse_parameters(prm);
      initial.parse_parameters(prm);
      failure.parse_parameters(prm);
      if (material.model == "von Mises")
        require(material.yield_strength < 1e299,
                "Material/Yield strength",
                "must be set for the von Mises model, below 1e299 Pa "
                "(larger stands for no yield: Material/Model = elastic)");

      const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
      const unsigned int n_ranks =
        dealii::Utilities::MPI::n_mpi_processes(comm);
      NodeSet nodes;
      if (!coupled && is_lattice_scene(scene))
        // A box lattice: each process makes its own nodes and ghosts.
        nodes =
          create_lattice_nodes(scene, rank, n_ranks, [&](const double spacing) {
            return pd_parameters.horizon_for_spacing(spacing);
          });
      else
        nodes = create_distributed_nodes(subdomain, rank, n_ranks);
      boundary.parse_parameters(prm, nodes.spacing);
      model = std::make_unique<CorrespondenceModel>(std::move(nodes),
                                                    pd_parameters,
                                                    material,
                                                    scene.get_notches());
      const NodeSet &node_set = model->get_nodes();
      ghosts                  = std::make_unique<GhostExchange>(node_set, comm);
      if (coupled)
        {
          slaved.resize(node_set.n_local());
          model->weight.resize(node_set.n_local());
          for (unsigned int l = 0; l < node_set.n_local(); ++l)
            {
              const std::size_t c = subdomain->index_of(node_set.global_id[l]);
              slaved[l]           = subdomain->slaved[c];
              model->weight[l]    = subdomain->weight[c];
            }
          const BondFamilies &bonds = model->get_bonds();
          breaking.protect(slaved, bonds);
          // The ghost layer's nodes beyond the reach of every free node.
          model->inert.assign(node_set.n_local(), 0);
          for (unsigned int i = 0; i < node_set.n_owned; ++i)
            if (slaved[i] && model->weight[i] == 0)
              {
                bool reached = false;
                for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1];
                     ++b)
                  reached = reached || !slaved[bonds.neighbor[b]];
                model->inert[i] = !reached;
              }
        }

      // A slaved node's mass belongs to the finite elements it follows.
      const double rho = model->get_density();
      Base::assign_on_huge_pages(force, 3 * node_set.n_owned, 0.);
      Base::resize_on_huge_pages(mass, 3 * node_set.n_owned);
      Base::resize_on_huge_pages(inverse_mass, 3 * node_set.n_owned);
      for (unsigned int i = 0; i < node_set.n_owned; ++i)
        for (unsigned int d = 0; d < 3; ++d)
          {
            const bool free         = !coupled || !slaved[i];
            mass[3 * i + d]         = free ? rho * node_set.volume[i] : 0.;
            inverse_mass[3 * i + d] = free ? 1. / mass[3 * i + d] : 0.;
          }

      // The components each condition prescribes (owned nodes; the check
      // is over all processes).
      for (const auto &bc : boundary.conditions)
        {
          require(coupled || bc.boundary_id < 0,
                  bc.name + "/Boundary id",
                  "selects faces of a finite element mesh; peridynamic "
                  "nodes are selected by Region (set Boundary id = -1)");
          TimeIntegration::PrescribedComponents components;
          components.is_displacement =
            bc.type == Geometry::BoundaryCondition::Type::displacement;
          components.function = bc.function.get();
          // Coupled: faces of the mesh are the finite elements' business.
          if (bc.boundary_id >= 0)
            {
              prescribed.push_back(std::move(components));
              continue;
            }
          bool any = false;
          for (unsigned int i = 0; i < node_set.n_owned; ++i)
            if (bc.region.contains(node_set.reference_position[i]) &&
                (!coupled || !slaved[i]))
              {
                any = true;
                for (unsigned int d = 0; d < 3; ++d)
                  if (bc.components[d])
                    components.add(3 * i + d,
                                   d,
                                   node_set.reference_position[i]);
              }
          // A coupled scene checks both regions together.
          require(coupled || dealii::Utilities::MPI::logical_or(any, comm),
                  bc.name + "/Region",
                  "'" + bc.region.description() +
                    "' contains no node of the body");
          prescribed.push_back(std::move(components));
        }
      {
        std::vector<std::string> names;
        for (const auto &bc : boundary.conditions)
          names.push_back(bc.name);
        TimeIntegration::check_no_overlap(prescribed,
                                          names,
                                          3 * node_set.n_owned,
                                          comm);
      }
      prescribed_component =
        TimeIntegration::prescribed_mask(prescribed, 3 * node_set.n_owned);

      for (const Point<3> &p :
           coupled ? subdomain->probes : Geometry::parse_probe_points(prm))
        {
          // The nearest owned node here, then the nearest of all (ties to
          // the smaller global identity); only its owner keeps the index.
          std::pair<unsigned int, double> nearest(
            dealii::numbers::invalid_unsigned_int,
            std::numeric_limits<double>::max());
          for (unsigned int i = 0; i < node_set.n_owned; ++i)
            {
              if (coupled && slaved[i])
                continue;
              const double d = node_set.reference_position[i].distance(p);
              if (d < nearest.second ||
                  (d == nearest.second &&
                   node_set.global_id[i] < node_set.global_id[nearest.first]))
                nearest = {i, d};
            }
          const auto candidates = dealii::Utilities::MPI::all_gather(
            comm,
            std::make_pair(nearest.second,
                           nearest.first < node_set.n_owned ?
                             node_set.global_id[nearest.first] :
                             std::numeric_limits<std::uint64_t>::max()));
          const auto best =
            *std::min_element(candidates.begin(), candidates.end());
          const bool mine = nearest.first < node_set.n_owned &&
                            best.second == node_set.global_id[nearest.first];
          nearest.second = best.first;
          if (!mine)
            nearest.first = dealii::numbers::invalid_unsigned_int;
          if (nearest.second > node_set.spacing)
            {
              std::ostringstream msg;
              msg << "the point (" << p << ") is " << nearest.second
                  << " m from the nearest node, more than one spacing ("
                  << node_set.spacing << " m): it lies outside the body";
              throw InputError("Probes/Points", msg.str());
            }
          probe_nodes.push_back(nearest.first);
        }

      // Shape tensors now, so that a too-small horizon stops here (on every
      // process); they depend on the bonds alone, which change only where
      // they break.
      Base::collectively(comm, [&]() { model->initialize_shape_tensors(); });
      find_setup_warnings();
    }



    void
    PeridynamicRegion::find_setup_warnings()
    {
      setup_warnings       = material.warnings();
      const double spacing = model->get_nodes().spacing;
      const double factor  = model->get_horizon() / spacing;
      if (factor < minimum_comfortable_horizon_factor)
        {
          std::ostringstream msg;
          msg << (pd_parameters.horizon > 0 ?
                    "Peridynamics/Horizon = " +
                      Base::to_string(pd_parameters.horizon) +
                      " m gives a horizon factor " :
                    "Peridynamics/Horizon factor = ")
              << factor << " (delta / dx) is below "
              << minimum_comfortable_horizon_factor
              << ": families near surfaces are too small for a "
                 "well-conditioned shape tensor K, and the results depend "
                 "on the lattice (the paper uses 3.015)";
          setup_warnings.push_back(msg.str());
        }
      // The worst-conditioned shape tensor of all processes.
      const auto   worst = model->worst_conditioned_node();
      const auto   all = dealii::Utilities::MPI::all_gather(comm, worst.first);
      unsigned int owner = 0;
      for (unsigned int r = 1; r < all.size(); ++r)
        if (all[r] > all[owner])
          owner = r;
      if (all[owner] > CorrespondenceModel::warning_condition)
        {
          std::ostringstream msg;
          const bool         mine =
            dealii::Utilities::MPI::this_mpi_process(comm) == owner;
          msg << (pd_parameters.horizon > 0 ? "Peridynamics/Horizon" :
                                              "Peridynamics/Horizon factor")
              << ": the shape tensor K of "
              << dealii::Utilities::MPI::broadcast(
                   comm,
                   mine ? describe_node(worst.second) : std::string(),
                   owner)
              << " has condition number " << all[owner] << ", above "
              << CorrespondenceModel::warning_condition
              << ": its family is nearly planar or one-sided, so its "
                 "deformation gradient is poorly determined (above "
                 "Peridynamics/Maximum shape tensor condition number = "
              << pd_parameters.max_shape_tensor_condition
              << " a node is rejected)";
          setup_warnings.push_back(msg.str());
        }
    }



    std::vector<std::string>
    PeridynamicRegion::warnings() const
    {
      std::vector<std::string> all = setup_warnings;
      all.insert(all.end(), scene.warnings().begin(), scene.warnings().end());
      return all;
    }



    double
    PeridynamicRegion::stable_time_step_ratio()
    {
      // Bonds only break: with none broken since the last call (the count
      // is of all processes), the ratio stands.
      if (breaking.n_broken_bonds() != broken_at_ratio)
        {
          broken_at_ratio = breaking.n_broken_bonds();
          time_step_ratio = std::min(
            1.,
            dealii::Utilities::MPI::min(model->minimum_node_time_step(), comm) /
              initial_node_time_step);
        }
      return time_step_ratio;
    }



    std::string
    PeridynamicRegion::size_summary() const
    {
      const NodeSet     &nodes = model->get_nodes();
      std::ostringstream out;
      const double       n_bonds = dealii::Utilities::MPI::sum(
        static_cast<double>(model->get_bonds().n_bonds()), comm);
      out << "  peridynamic nodes      " << nodes.n_global << "\n"
          << "  bonds (directed)       " << n_bonds << " ("
          << n_bonds / std::max(1u, nodes.n_global) << " per node)\n"
          << "  spacing, horizon       " << nodes.spacing << " m, "
          << model->get_horizon() << " m\n"
          << "  material               " << material.model
          << ", E = " << material.youngs_modulus
          << " Pa, nu = " << material.poissons_ratio
          << ", rho = " << material.density << " kg/m^3\n"
          << "  bond failure           " << (failure.active() ? "on" : "off")
          << "\n";
      return out.str();
    }



    double
    PeridynamicRegion::stable_time_step(dealii::ConditionalOStream &out) const
    {
      const double c0    = material.dilatational_wave_speed();
      const double paper = model->get_horizon() / c0;
      const double bond =
        dealii::Utilities::MPI::min(model->bond_stiffness_time_step(), comm);
      out << "  stable step, delta/c0  " << paper
          << " s (Warren et al. 2009; not conservative)\n"
          << "  stable step, bonds     " << bond
          << " s (Silling & Askari 2005 bound)\n";
      return std::min(paper, bond);
    }



    double
    PeridynamicRegion::wave_speed() const
    {
      return material.dilatational_wave_speed();
    }



    TimeIntegration::StateView
    PeridynamicRegion::state()
    {
      TimeIntegration::StateView s;
      const unsigned int         n_owned = model->get_nodes().n_owned;
      s.n                                = 3 * n_owned;
      s.n_nodes                          = n_owned;
      if (n_owned > 0)
        {
          s.displacement = &model->displacement[0][0];
          s.velocity     = &model->velocity[0][0];
        }
      s.force        = force.data();
      s.mass         = mass.data();
      s.inverse_mass = inverse_mass.data();
      s.body_acceleration =
        body_acceleration.empty() ? nullptr : body_acceleration.data();
      s.prescribed = prescribed_component.data();
      return s;
    }



    NodeSet
    PeridynamicRegion::create_distributed_nodes(
      const Subdomain   *subdomain,
      const unsigned int rank,
      const unsigned int n_ranks) const
    {
      // Every process builds the same node list from the cells (of the
      // whole body, or of the part a coupling found) and keeps its block
      // of it.
      const CellGeometry whole = coupled ? CellGeometry() : scene_cells(scene);
      NodeSet            all = create_nodes(coupled ? subdomain->cells : whole);
      std::vector<int>   imposed_owner;
      if (coupled)
        {
          // Zones: pd where only peridynamics acts, overlap where the
          // weight blends, fe for the ghost layer (weight 0). The nodes'
          // identities: from the part's cells to the whole body's.
          imposed_owner.resize(all.n_global);
          for (unsigned int p = 0; p < all.n_global; ++p)
            {
              const auto c     = all.global_id[p];
              imposed_owner[p] = subdomain->owner[c];
              all.zone[p]      = static_cast<std::uint8_t>(
                !subdomain->slaved[c]    ? Geometry::Zone::pd :
                     subdomain->weight[c] > 0 ? Geometry::Zone::overlap :
                                                Geometry::Zone::fe);
              all.global_id[p] = subdomain->global_id[c];
            }
        }
      return distribute_nodes(all,
                              rank,
                              n_ranks,
                              pd_parameters.horizon_for_spacing(all.spacing),
                              imposed_owner);
    }



    void
    PeridynamicRegion::set_initial_conditions()
    {
      // All components of a node in one call: each call looks up the
      // parser's per-thread data under a lock.
      const NodeSet         &nodes = model->get_nodes();
      dealii::Vector<double> u(3), v(3);
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          initial.displacement->vector_value(nodes.reference_position[i], u);
          initial.velocity->vector_value(nodes.reference_position[i], v);
          for (unsigned int d = 0; d < 3; ++d)
            {
              model->displacement[i][d] = u[d];
              model->velocity[i][d]     = v[d];
            }
        }
    }



    void
    PeridynamicRegion::evaluate_body_force(const double t)
    {
      if (!initial.has_body_force)
        return;
      // Serially: muparser's time is shared.
      const NodeSet &nodes = model->get_nodes();
      initial.body_acceleration->set_time(t);
      Base::resize_on_huge_pages(body_acceleration, 3 * nodes.n_owned);
      dealii::Vector<double> b(3);
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          initial.body_acceleration->vector_value(nodes.reference_position[i],
                                                  b);
          for (unsigned int d = 0; d < 3; ++d)
            body_acceleration[3 * i + d] = b[d];
        }
    }



    void
    PeridynamicRegion::update_configuration()
    {
      dealii::TimerOutput::Scope scope(timer, "pd: configuration");
      energy_current       = false;
      const NodeSet &nodes = model->get_nodes();
      // On the threads: the kick and drift left the displacements spread
      // over both cores' caches.
      dealii::parallel::apply_to_subranges(
        0u,
        nodes.n_owned,
        [&](const unsigned int begin, const unsigned int end) {
          for (unsigned int i = begin; i < end; ++i)
            model->current_position[i] =
              nodes.reference_position[i] + model->displacement[i];
        },
        1024);
      exchange_ghost_motion();
    }



    void
    PeridynamicRegion::exchange_ghost_motion()
    {
      // The kernels take displacement differences; the failure check and
      // the fragments take positions, formed here as the owner forms them.
      ghosts->update(model->displacement);
      ghosts->update(model->velocity);
      const NodeSet &nodes = model->get_nodes();
      for (unsigned int i = nodes.n_owned; i < nodes.n_local(); ++i)
        model->current_position[i] =
          nodes.reference_position[i] + model->displacement[i];
    }



    void
    PeridynamicRegion::initialize_forces()
    {
      exchange_ghost_motion();
      Base::collectively(comm, [&]() { model->initialize_kinematics(); });
      ghosts->update(model->get_force_operators());
      initial_node_time_step =
        dealii::Utilities::MPI::min(model->minimum_node_time_step(), comm);
      time_step_ratio = 1;
      broken_at_ratio = 0;
      initialize_critical_values(failure, *model, material.bulk_modulus());
      compute_forces(0);
    }



    void
    PeridynamicRegion::compute_kinematics()
    {
      dealii::TimerOutput::Scope scope(timer, "pd: deformation gradients");
      // The inert nodes' F serves only the figures of a complete step.
      model->compute_deformation_gradients(complete_check_requested);
    }



    void
    PeridynamicRegion::update_stresses(const double dt)
    {
      time_of_configuration = time_of_forces + dt;
      dealii::TimerOutput::Scope scope(timer, "pd: stress update");
      model->update_stresses(dt);
    }



    void
    PeridynamicRegion::break_bonds()
    {
      if (!failure.active())
        return;
      dealii::TimerOutput::Scope scope(timer, "pd: bond failure");
      breaking.apply(failure, *model, ghosts.get(), complete_check_requested);
      if (coupled && breaking.n_critical_protected_bonds() > 0 &&
          !overlap_warning_given)
        {
          overlap_warning_given = true;
          if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
            std::cout << "Warning: at t = " << time_of_configuration
                      << " s a bond with an end in the overlap or the ghost "
                         "layer reached the failure criterion ("
                      << failure.criteria_description() << ") at the node at ("
                      << breaking.critical_protected_bond_position()
                      << "); such bonds do not break: the PD zone is too "
                         "small for this scene. (Bonds with both ends slaved "
                         "are tested at output steps and every 10 steps.)"
                      << std::endl;
        }
    }



    std::vector<unsigned int>
    PeridynamicRegion::slaved_nodes() const
    {
      std::vector<unsigned int> list;
      for (unsigned int i = 0; i < model->get_nodes().n_owned; ++i)
        if (coupled && slaved[i])
          list.push_back(i);
      return list;
    }



    void
    PeridynamicRegion::compute_forces(const double t)
    {
      time_of_forces           = t;
      complete_check_requested = false;
      dealii::TimerOutput::Scope scope(timer, "pd: force state");
      ghosts->update(model->get_force_operators());
      if (energy_requested)
        model->compute_force_densities(stabilization_sums);
      else
        model->compute_force_densities();
      energy_current   = energy_requested;
      energy_requested = false;
      // Nodal force V_i f_i, the integrator's convention.
      const NodeSet &nodes = model->get_nodes();
      dealii::parallel::apply_to_subranges(
        0u,
        nodes.n_owned,
        [&](const unsigned int begin, const unsigned int end) {
          for (unsigned int i = begin; i < end; ++i)
            for (unsigned int d = 0; d < 3; ++d)
              force[3 * i + d] = nodes.volume[i] * model->force_density[i][d];
        },
        1024);
    }



    double
    PeridynamicRegion::stress_work() const
    {
      const NodeSet &nodes = model->get_nodes();
      double         e     = 0;
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        e += (coupled ? model->weight[i] : 1.) * nodes.volume[i] *
             model->strain_energy_density[i];
      return e;
    }



    double
    PeridynamicRegion::strain_energy() const
    {
      latest_control_energy = model->stabilization_energy(
        energy_current ? &stabilization_sums : nullptr);
      return strain_energy_estimate();
    }



    double
    PeridynamicRegion::strain_energy_estimate() const
    {
      return dealii::Utilities::MPI::sum(stress_work() + latest_control_energy,
                                         comm);
    }



    TimeIntegration::DamageStatistics
    PeridynamicRegion::damage_statistics()
    {
      // Bonds only break: with no new broken bond (of the whole body) the
      // damaged nodes and the fragments are those of the last call, and
      // the search over all bonds is skipped.
      const NodeSet &nodes = model->get_nodes();
      if (!damage_known || breaking.n_broken_bonds() != broken_at_damage)
        {
          // A pass over every family: on the threads (an integer sum, the
          // same on any number of them).
          const unsigned long damaged =
            dealii::parallel::accumulate_from_subranges<unsigned long>(
              [&](const unsigned int begin, const unsigned int end) {
                unsigned long count = 0;
                for (unsigned int i = begin; i < end; ++i)
                  count += model->is_damaged(i);
                return count;
              },
              0u,
              nodes.n_owned,
              512);
          damaged_nodes = dealii::Utilities::MPI::sum(damaged, comm);
          if (coupled && permanent_bonds_valid)
            {
              bool any_detached = false;
              for (unsigned int i = 0; i < nodes.n_owned; ++i)
                any_detached = any_detached || model->detached[i];
              permanent_bonds_valid =
                !dealii::Utilities::MPI::logical_or(any_detached, comm);
              if (!permanent_bonds_valid)
                permanent_bonds.reset();
              else if (!permanent_bonds)
                permanent_bonds = std::make_unique<PermanentComponents>(
                  permanent_components(nodes, model->get_bonds(), slaved));
            }
          fragments        = find_fragments(nodes,
                                     model->get_bonds(),
                                     failure.minimum_fragment_size,
                                     ghosts.get(),
                                     permanent_bonds.get());
          broken_at_damage = breaking.n_broken_bonds();
          damage_known     = true;
        }
      TimeIntegration::DamageStatistics statistics;
      statistics.broken_bonds           = breaking.n_broken_bonds();
      statistics.damaged_nodes          = damaged_nodes;
      statistics.fragments              = fragments.n_fragments;
      statistics.overlap_critical_bonds = breaking.n_critical_protected_bonds();
      return statistics;
    }



    TimeIntegration::ProbeSample
    PeridynamicRegion::sample(const unsigned int i) const
    {
      return sample(i, model->damage(i));
    }



    TimeIntegration::ProbeSample
    PeridynamicRegion::sample(const unsigned int i, const double damage) const
    {
      TimeIntegration::ProbeSample s;
      s.position     = model->get_nodes().reference_position[i];
      s.displacement = model->displacement[i];
      s.velocity     = model->velocity[i];
      s.stress       = model->cauchy_stress[i];
      s.strain       = model->lagrangian_strain(i);
      s.von_mises    = Materials::von_mises_stress(s.stress);
      s.damage       = damage;
      return s;
    }



    namespace
    {
      constexpr unsigned int n_sample_values = 23;

      void
      pack(const TimeIntegration::ProbeSample &s, double *v)
      {
        unsigned int c = 0;
        for (unsigned int d = 0; d < 3; ++d)
          v[c++] = s.position[d];
        for (unsigned int d = 0; d < 3; ++d)
          v[c++] = s.displacement[d];
        for (unsigned int d = 0; d < 3; ++d)
          v[c++] = s.velocity[d];
        for (unsigned int k = 0; k < 6; ++k)
          v[c++] = s.stress.access_raw_entry(k);
        for (unsigned int k = 0; k < 6; ++k)
          v[c++] = s.strain.access_raw_entry(k);
        v[c++] = s.von_mises;
        v[c++] = s.damage;
      }

      TimeIntegration::ProbeSample
      unpack(const double *v)
      {
        TimeIntegration::ProbeSample s;
        unsigned int                 c = 0;
        for (unsigned int d = 0; d < 3; ++d)
          s.position[d] = v[c++];
        for (unsigned int d = 0; d < 3; ++d)
          s.displacement[d] = v[c++];
        for (unsigned int d = 0; d < 3; ++d)
          s.velocity[d] = v[c++];
        for (unsigned int k = 0; k < 6; ++k)
          s.stress.access_raw_entry(k) = v[c++];
        for (unsigned int k = 0; k < 6; ++k)
          s.strain.access_raw_entry(k) = v[c++];
        s.von_mises = v[c++];
        s.damage    = v[c++];
        return s;
      }
    } // namespace



    std::vector<TimeIntegration::ProbeSample>
    PeridynamicRegion::probe_samples() const
    {
      // The owner fills its rows, a sum brings them to every process.
      const unsigned int  n_owned = model->get_nodes().n_owned;
      std::vector<double> local(probe_nodes.size() * n_sample_values, 0.);
      for (unsigned int p = 0; p < probe_nodes.size(); ++p)
        if (probe_nodes[p] < n_owned)
          pack(sample(probe_nodes[p]), &local[p * n_sample_values]);
      std::vector<double> gathered(local.size());
      dealii::Utilities::MPI::sum(local, comm, gathered);
      std::vector<TimeIntegration::ProbeSample> samples;
      for (unsigned int p = 0; p < probe_nodes.size(); ++p)
        samples.push_back(unpack(&gathered[p * n_sample_values]));
      return samples;
    }



    void
    PeridynamicRegion::field_frame(TimeIntegration::FieldFrame &frame) const
    {
      const NodeSet           &nodes = model->get_nodes();
      std::vector<std::string> names = {
        "displacement_x", "displacement_y", "displacement_z", "velocity_x",
        "velocity_y",     "velocity_z",     "stress_xx",      "stress_xy",
        "stress_xz",      "stress_yy",      "stress_yz",      "stress_zz",
        "von_mises",      "strain_xx",      "strain_xy",      "strain_xz",
        "strain_yy",      "strain_yz",      "strain_zz",      "plastic_strain",
        "damage",         "fragment"};
      if (coupled)
        names.push_back("alpha");
      // The nodes do not move in the reference configuration, but a
      // fragment's detachment or a restart may change them. A geometry is
      // not changed once it is in a frame (the writers keep it as written):
      // a new one when the owned nodes differ from the last frame's.
      const auto owned_begin = nodes.reference_position.begin();
      const auto owned_end   = owned_begin + nodes.n_owned;
      if (!frame.geometry || !std::equal(owned_begin,
                                         owned_end,
                                         frame.geometry->points.begin(),
                                         frame.geometry->points.end()))
        {
          auto geometry = std::make_shared<TimeIntegration::FieldGeometry>();
          geometry->points.assign(owned_begin, owned_end);
          frame.geometry = geometry;
        }
      frame.set_columns(names, nodes.n_owned);
      // The damage is a pass over each family: made again only when bonds
      // broke since the last frame.
      if (frame_damage.size() != nodes.n_owned ||
          broken_at_frame_damage != breaking.n_broken_bonds())
        {
          frame_damage.resize(nodes.n_owned);
          dealii::parallel::apply_to_subranges(
            0u,
            nodes.n_owned,
            [&](const unsigned int begin, const unsigned int end) {
              for (unsigned int i = begin; i < end; ++i)
                frame_damage[i] = model->damage(i);
            },
            512);
          broken_at_frame_damage = breaking.n_broken_bonds();
        }
      frame.fill_rows([&](const unsigned int i, double *v) {
        const TimeIntegration::ProbeSample s = sample(i, frame_damage[i]);
        unsigned int                       c = 0;
        for (unsigned int d = 0; d < 3; ++d)
          v[c++] = s.displacement[d];
        for (unsigned int d = 0; d < 3; ++d)
          v[c++] = s.velocity[d];
        for (const auto &p : TimeIntegration::tensor_entries)
          v[c++] = s.stress[p[0]][p[1]];
        v[c++] = s.von_mises;
        for (const auto &p : TimeIntegration::tensor_entries)
          v[c++] = s.strain[p[0]][p[1]];
        v[c++] = model->material_state[i].equivalent_plastic_strain;
        v[c++] = s.damage;
        v[c++] = i < fragments.fragment_of_node.size() ?
                   fragments.fragment_of_node[i] :
                   0;
        if (coupled)
          v[c++] = model->weight[i];
      });
    }



    std::string
    PeridynamicRegion::describe_node(const unsigned int k) const
    {
      const NodeSet     &nodes = model->get_nodes();
      std::ostringstream out;
      out << "node " << nodes.global_id[k] << " at ("
          << nodes.reference_position[k] << ")";
      return out.str();
    }



    namespace
    {
      constexpr unsigned int numbers_invalid =
        std::numeric_limits<unsigned int>::max();

      /** The first @p n values of @p v (the owned nodes' part). */
      template <typename T>
      void
      write_owned(Base::ArchiveWriter  &out,
                  const std::vector<T> &v,
                  const std::size_t     n)
      {
        out.write<std::uint64_t>(n);
        out.write_bytes(v.data(), n * sizeof(T));
      }

      /** An array of @p n values of a writer's nodes, checked. */
      template <typename T>
      std::vector<T>
      read_owned(Base::ArchiveReader &in, const std::size_t n)
      {
        std::vector<T> v;
        in.read(v);
        if (v.size() != n)
          throw Base::ArchiveError("checkpoint file '" + in.get_filename() +
                                   "' has arrays of different lengths");
        return v;
      }
    } // namespace



    void
    PeridynamicRegion::save_state(Base::ArchiveWriter &out) const
    {
      const NodeSet      &nodes = model->get_nodes();
      const BondFamilies &bonds = model->get_bonds();
      const std::size_t   n     = nodes.n_owned;
      out.tag("pd nodes");
      write_owned(out, nodes.global_id, n);
      write_owned(out, model->displacement, n);
      write_owned(out, model->velocity, n);
      write_owned(out, model->force_density, n);
      write_owned(out, force, 3 * n);
      out.tag("pd material points");
      write_owned(out, model->shape_tensor_inverse, n);
      write_owned(out, model->displacement_gradient, n);
      write_owned(out, model->deformation_gradient_rate, n);
      write_owned(out, model->rotation, n);
      write_owned(out, model->left_stretch, n);
      write_owned(out, model->material_state, n);
      write_owned(out, model->cauchy_stress, n);
      write_owned(out, model->strain_energy_density, n);
      write_owned(out, model->detached, n);
      // Families are in a partition-independent order (Morton order of
      // the neighbours), so a node's bond states are its own.
      out.tag("pd bonds");
      std::vector<std::uint32_t> family_size(n);
      for (unsigned int i = 0; i < n; ++i)
        family_size[i] = bonds.offset[i + 1] - bonds.offset[i];
      out.write(family_size);
      write_owned(out, bonds.intact, bonds.offset[n]);
      out.tag("pd scalars");
      out.write(local_external_work);
      out.write<std::uint8_t>(overlap_warning_given);
      out.write(time_of_forces);
      out.write(time_of_configuration);
    }



    void
    PeridynamicRegion::load_state(
      const TimeIntegration::CheckpointSource &source)
    {
      const NodeSet     &nodes   = model->get_nodes();
      BondFamilies      &bonds   = model->get_bonds();
      const unsigned int n_owned = nodes.n_owned;
      std::unordered_map<std::uint64_t, unsigned int> local_of;
      local_of.reserve(n_owned);
      for (unsigned int i = 0; i < n_owned; ++i)
        local_of.emplace(nodes.global_id[i], i);

      Base::collectively(comm, [&]() {
        std::vector<std::uint8_t> found(n_owned, 0);
        double                    external_work = 0;
        std::uint8_t              warned        = 0;
        const bool                same = source.same_partition_writer >= 0;
        for (unsigned int w = 0; w < source.n_writers; ++w)
          {
            if (same && static_cast<int>(w) != source.same_partition_writer)
              continue;
            Base::ArchiveReader in = source.open(w);
            in.tag("pd nodes");
            const std::vector<std::uint64_t> id = [&] {
              std::vector<std::uint64_t> v;
              in.read(v);
              return v;
            }();
            const std::size_t m = id.size();
            // Where each of the writer's nodes lives here (or nowhere).
            std::vector<unsigned int> to(m, numbers_invalid);
            for (std::size_t k = 0; k < m; ++k)
              {
                const auto it = local_of.find(id[k]);
                if (it != local_of.end())
                  {
                    to[k] = it->second;
                    ++found[it->second];
                  }
              }
            auto scatter = [&](auto &target, const auto &values) {
              for (std::size_t k = 0; k < m; ++k)
                if (to[k] != numbers_invalid)
                  target[to[k]] = values[k];
            };
            scatter(model->displacement,
                    read_owned<dealii::Tensor<1, 3>>(in, m));
            scatter(model->velocity, read_owned<dealii::Tensor<1, 3>>(in, m));
            scatter(model->force_density,
                    read_owned<dealii::Tensor<1, 3>>(in, m));
            {
              const auto f = read_owned<double>(in, 3 * m);
              for (std::size_t k = 0; k < m; ++k)
                if (to[k] != numbers_invalid)
                  for (unsigned int d = 0; d < 3; ++d)
                    force[3 * to[k] + d] = f[3 * k + d];
            }
            in.tag("pd material points");
            scatter(model->shape_tensor_inverse,
                    read_owned<dealii::Tensor<2, 3>>(in, m));
            scatter(model->displacement_gradient,
                    read_owned<dealii::Tensor<2, 3>>(in, m));
            scatter(model->deformation_gradient_rate,
                    read_owned<dealii::Tensor<2, 3>>(in, m));
            scatter(model->rotation, read_owned<dealii::Tensor<2, 3>>(in, m));
            scatter(model->left_stretch,
                    read_owned<dealii::Tensor<2, 3>>(in, m));
            scatter(model->material_state,
                    read_owned<Materials::MaterialState>(in, m));
            scatter(model->cauchy_stress,
                    read_owned<dealii::SymmetricTensor<2, 3>>(in, m));
            scatter(model->strain_energy_density, read_owned<double>(in, m));
            scatter(model->detached, read_owned<std::uint8_t>(in, m));

            in.tag("pd bonds");
            const auto    family_size = read_owned<std::uint32_t>(in, m);
            std::uint64_t n_bonds     = 0;
            for (const std::uint32_t s : family_size)
              n_bonds += s;
            const auto    intact = read_owned<std::uint8_t>(in, n_bonds);
            std::uint64_t first  = 0;
            for (std::size_t k = 0; k < m; ++k)
              {
                const unsigned int i = to[k];
                if (i != numbers_invalid)
                  {
                    const unsigned int b0 = bonds.offset[i];
                    if (bonds.offset[i + 1] - b0 != family_size[k])
                      throw std::runtime_error(
                        "the checkpoint's node " + std::to_string(id[k]) +
                        " has " + std::to_string(family_size[k]) +
                        " bonds, the scene's " +
                        std::to_string(bonds.offset[i + 1] - b0) +
                        ": it was written for another scene");
                    for (unsigned int s = 0; s < family_size[k]; ++s)
                      {
                        bonds.intact[b0 + s] = intact[first + s];
                        bonds.clear_weight_if_broken(b0 + s);
                      }
                  }
                first += family_size[k];
              }

            in.tag("pd scalars");
            external_work += in.get<double>();
            warned |= in.get<std::uint8_t>();
            time_of_forces        = in.get<double>();
            time_of_configuration = in.get<double>();
          }
        for (unsigned int i = 0; i < n_owned; ++i)
          if (found[i] != 1)
            throw std::runtime_error(
              "the checkpoint holds node " +
              std::to_string(nodes.global_id[i]) + " " +
              std::to_string(found[i]) +
              " times instead of once: it was written for another scene");
        // The work done so far is of the whole body; with another
        // partition it is carried by the first process.
        local_external_work =
          same ? external_work :
                 (dealii::Utilities::MPI::this_mpi_process(comm) == 0 ?
                    external_work :
                    0.);
        overlap_warning_given = warned != 0;
      });

      model->recompute_node_time_steps();
      breaking.recount(*model, comm);
      // Recompute the step ratio and the damage figures at their next call.
      broken_at_ratio = std::numeric_limits<unsigned long>::max();
      damage_known    = false;
      frame_damage.clear();
      energy_current   = false;
      energy_requested = false;
    }
  } // namespace PD
} // namespace perideal
