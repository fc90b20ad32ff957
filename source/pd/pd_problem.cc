#include <perideal/damage/fragments.h>
#include <perideal/io/input_error.h>
#include <perideal/pd/pd_problem.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parallel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace perideal
{
  namespace PD
  {
    using dealii::Point;
    using dealii::SymmetricTensor;
    using dealii::Tensor;

    namespace
    {
      /** The three components of @p f at @p p (at the time set on f). */
      Tensor<1, 3>
      evaluate(const dealii::Function<3> &f, const Point<3> &p)
      {
        Tensor<1, 3> value;
        for (unsigned int d = 0; d < 3; ++d)
          value[d] = f.value(p, d);
        return value;
      }

      double
      von_mises(const SymmetricTensor<2, 3> &sigma)
      {
        const SymmetricTensor<2, 3> s = dealii::deviator(sigma);
        return std::sqrt(1.5 * (s * s));
      }
    } // namespace



    void
    PeridynamicProblem::declare_parameters(dealii::ParameterHandler &prm)
    {
      PDParameters::declare_parameters(prm);
      Damage::BondFailure::declare_parameters(prm);
    }



    PeridynamicProblem::PeridynamicProblem(dealii::ParameterHandler &prm,
                                           const IO::RunParameters  &run,
                                           dealii::TimerOutput      &timer,
                                           const MPI_Comm            comm)
      : run(run)
      , timer(timer)
      , comm(comm)
      , root(dealii::Utilities::MPI::this_mpi_process(comm) == 0)
    {
      scene.parse_parameters(prm);
      material.parse_parameters(prm);
      pd_parameters.parse_parameters(prm);
      initial.parse_parameters(prm);
      failure.parse_parameters(prm);
      if (material.model == "von Mises")
        require(material.yield_strength < 1e299,
                "Material/Yield strength",
                "must be set for the von Mises model");

      // Every process builds the same node list and keeps its block of
      // it; checks below therefore give the same verdict everywhere.
      dealii::Triangulation<3> tria;
      scene.create_triangulation(tria);
      const NodeSet all = create_nodes(tria);
      NodeSet       nodes =
        distribute_nodes(all,
                         dealii::Utilities::MPI::this_mpi_process(comm),
                         dealii::Utilities::MPI::n_mpi_processes(comm),
                         pd_parameters.horizon_for_spacing(all.spacing));
      boundary.parse_parameters(prm, nodes.spacing);
      model = std::make_unique<CorrespondenceModel>(std::move(nodes),
                                                    pd_parameters,
                                                    material,
                                                    scene.get_notches());
      const NodeSet &node_set = model->get_nodes();
      ghosts                  = std::make_unique<GhostExchange>(node_set, comm);

      // Node sets of the boundary conditions (owned nodes; the check is
      // over all processes).
      prescribed.assign(node_set.n_owned, 0);
      for (const auto &bc : boundary.conditions)
        {
          std::vector<unsigned int> selected;
          for (unsigned int i = 0; i < node_set.n_owned; ++i)
            if (bc.region.contains(node_set.reference_position[i]))
              {
                selected.push_back(i);
                for (unsigned int d = 0; d < 3; ++d)
                  if (bc.components[d])
                    prescribed[i] |= (1u << d);
              }
          const bool any =
            dealii::Utilities::MPI::logical_or(!selected.empty(), comm);
          require(any,
                  bc.name + "/Region",
                  "'" + bc.region.description() +
                    "' contains no node of the body");
          bc_nodes.push_back(std::move(selected));
        }

      for (const Point<3> &p : IO::parse_probe_points(prm))
        {
          // The nearest owned node here, then the nearest of all (ties to
          // the smaller global identity); only its owner keeps the index.
          std::pair<unsigned int, double> nearest(
            dealii::numbers::invalid_unsigned_int,
            std::numeric_limits<double>::max());
          for (unsigned int i = 0; i < node_set.n_owned; ++i)
            {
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

      // Shape tensors now, so that a too-small horizon stops here.
      initialize_model();
    }



    void
    PeridynamicProblem::initialize_model()
    {
      // An input error found on one process stops all of them.
      std::string error;
      try
        {
          ghosts->update(model->current_position);
          ghosts->update(model->velocity);
          model->initialize();
        }
      catch (const InputError &e)
        {
          error = e.what();
        }
      for (const std::string &e :
           dealii::Utilities::MPI::all_gather(comm, error))
        if (!e.empty())
          throw std::runtime_error(e);
      ghosts->update(model->get_force_operators());
    }



    std::string
    PeridynamicProblem::size_summary() const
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
    PeridynamicProblem::stable_time_step(dealii::ConditionalOStream &out) const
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



    void
    PeridynamicProblem::initialize(const double dt)
    {
      const NodeSet &nodes = model->get_nodes();
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          model->displacement[i] =
            evaluate(*initial.displacement, nodes.reference_position[i]);
          model->velocity[i] =
            evaluate(*initial.velocity, nodes.reference_position[i]);
        }
      for (unsigned int c = 0; c < boundary.conditions.size(); ++c)
        {
          const auto &bc = boundary.conditions[c];
          // The condition overrides the initial conditions on its
          // components; a prescribed displacement also sets the initial
          // velocity to its rate over the first step, so that the initial
          // state is consistent with the motion the condition imposes.
          const bool is_displacement =
            bc.type == Geometry::BoundaryCondition::Type::displacement;
          for (const unsigned int i : bc_nodes[c])
            {
              const Point<3> &X = nodes.reference_position[i];
              bc.function->set_time(0);
              const Tensor<1, 3> g0 = evaluate(*bc.function, X);
              bc.function->set_time(dt);
              const Tensor<1, 3> g1 = evaluate(*bc.function, X);
              for (unsigned int d = 0; d < 3; ++d)
                if (bc.components[d])
                  {
                    if (is_displacement)
                      {
                        model->displacement[i][d] = g0[d];
                        model->velocity[i][d]     = (g1[d] - g0[d]) / dt;
                      }
                    else
                      model->velocity[i][d] = g0[d];
                  }
            }
        }
      for (unsigned int i = 0; i < nodes.n_local(); ++i)
        model->current_position[i] =
          nodes.reference_position[i] + model->displacement[i];
      initialize_model(); // exchanges positions and velocities first
      failure.initialize(*model, material.bulk_modulus());
      model->compute_force_densities();

      if (root)
        {
          std::filesystem::create_directories(run.output_directory);
          probes.open(run.output_directory);
          statistics.open(run.output_directory);
          if (run.write_vtu || run.write_hdf5)
            field_output = std::make_unique<IO::PointOutput>(
              run.output_directory, "pd_fields", run.write_vtu, run.write_hdf5);
        }
    }



    void
    PeridynamicProblem::apply_boundary_conditions(const double t,
                                                  const double dt)
    {
      const NodeSet &nodes = model->get_nodes();
      const double   rho   = model->get_density();
      for (unsigned int c = 0; c < boundary.conditions.size(); ++c)
        {
          const auto &bc = boundary.conditions[c];
          const bool  is_displacement =
            bc.type == Geometry::BoundaryCondition::Type::displacement;
          // A velocity condition gives the mean velocity over the step, the
          // one the central difference uses.
          bc.function->set_time(is_displacement ? t : t - 0.5 * dt);
          for (const unsigned int i : bc_nodes[c])
            {
              const Tensor<1, 3> g =
                evaluate(*bc.function, nodes.reference_position[i]);
              for (unsigned int d = 0; d < 3; ++d)
                if (bc.components[d])
                  {
                    const double v_free = model->velocity[i][d];
                    const double v_new =
                      is_displacement ?
                        (g[d] - (model->displacement[i][d] - dt * v_free)) /
                          dt :
                        g[d];
                    // Work of the reaction impulse m (v_new - v_free) over
                    // the step's displacement dt v_new.
                    work_external +=
                      rho * nodes.volume[i] * (v_new - v_free) * v_new;
                    model->velocity[i][d] = v_new;
                    model->displacement[i][d] =
                      is_displacement ?
                        g[d] :
                        model->displacement[i][d] - dt * v_free + dt * v_new;
                  }
            }
        }
    }



    void
    PeridynamicProblem::advance(const double time, const double dt)
    {
      const NodeSet &nodes      = model->get_nodes();
      const double   rho        = model->get_density();
      const bool     body_force = initial.has_body_force;
      {
        dealii::TimerOutput::Scope scope(timer, "pd: time integration");
        // Body force at t^n, evaluated serially (muparser's time is shared).
        if (body_force)
          {
            initial.body_acceleration->set_time(time);
            body_acceleration.resize(nodes.n_owned);
            for (unsigned int i = 0; i < nodes.n_owned; ++i)
              body_acceleration[i] = evaluate(*initial.body_acceleration,
                                              nodes.reference_position[i]);
          }
        // v^{n+1} = v^n + dt a^n, u^{n+1} = u^n + dt v^{n+1} (eq. 12).
        dealii::parallel::apply_to_subranges(
          0u,
          nodes.n_owned,
          [&](const unsigned int begin, const unsigned int end) {
            for (unsigned int i = begin; i < end; ++i)
              {
                Tensor<1, 3> a = model->force_density[i] / rho;
                if (body_force)
                  a += body_acceleration[i];
                model->velocity[i] += dt * a;
                model->displacement[i] += dt * model->velocity[i];
              }
          },
          1024);
        // Work of the body force over the step's displacement dt v^{n+1}.
        if (body_force)
          for (unsigned int i = 0; i < nodes.n_owned; ++i)
            work_external += rho * nodes.volume[i] * dt *
                             (body_acceleration[i] * model->velocity[i]);
        apply_boundary_conditions(time + dt, dt);
        double vmax = 0;
        for (unsigned int i = 0; i < nodes.n_owned; ++i)
          {
            model->current_position[i] =
              nodes.reference_position[i] + model->displacement[i];
            const double s = model->velocity[i].norm_square();
            vmax           = (s > vmax || !std::isfinite(s)) ? s : vmax;
          }
        // A non-finite speed anywhere must reach every process.
        max_speed = std::isfinite(vmax) ? std::sqrt(vmax) :
                                          std::numeric_limits<double>::max();
        max_speed = dealii::Utilities::MPI::max(max_speed, comm);
        ghosts->update(model->current_position);
        ghosts->update(model->velocity);
      }
      compute_forces(dt);
      ++step_count;
    }



    void
    PeridynamicProblem::compute_forces(const double dt)
    {
      {
        dealii::TimerOutput::Scope scope(timer, "pd: deformation gradients");
        model->compute_deformation_gradients();
      }
      {
        dealii::TimerOutput::Scope scope(timer, "pd: stress update");
        model->update_stresses(dt);
      }
      if (failure.active())
        {
          dealii::TimerOutput::Scope scope(timer, "pd: bond failure");
          failure.break_bonds(*model, ghosts.get());
        }
      {
        dealii::TimerOutput::Scope scope(timer, "pd: force state");
        ghosts->update(model->get_force_operators());
        model->compute_force_densities();
      }
    }



    TimeIntegration::StabilityReport
    PeridynamicProblem::check_stability() const
    {
      TimeIntegration::StabilityReport report;
      const double                     limit =
        TimeIntegration::runaway_speed(material.dilatational_wave_speed());
      if (!TimeIntegration::is_runaway(max_speed,
                                       material.dilatational_wave_speed()))
        return report;
      // The fastest owned node here, then the fastest of all.
      const NodeSet        &nodes = model->get_nodes();
      std::array<double, 5> worst{{-1., 0., 0., 0., 0.}};
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          double s = model->velocity[i].norm();
          if (!std::isfinite(s))
            s = std::numeric_limits<double>::infinity();
          if (s > worst[0])
            worst = {{s,
                      static_cast<double>(nodes.global_id[i]),
                      nodes.reference_position[i][0],
                      nodes.reference_position[i][1],
                      nodes.reference_position[i][2]}};
        }
      const auto all = dealii::Utilities::MPI::all_gather(comm, worst);
      worst          = *std::max_element(all.begin(), all.end());
      const double       worst_speed = worst[0];
      std::ostringstream msg;
      msg << "the speed of node " << static_cast<std::uint64_t>(worst[1])
          << " at (" << Point<3>(worst[2], worst[3], worst[4]) << ") is "
          << (std::isfinite(worst_speed) ? worst_speed : std::nan("")) << " m/s"
          << (std::isfinite(worst_speed) ?
                ", above ten times the wave speed (" :
                " (")
          << limit << " m/s)";
      report.stable  = false;
      report.message = msg.str();
      return report;
    }



    IO::ProbeSample
    PeridynamicProblem::sample(const unsigned int i) const
    {
      IO::ProbeSample s;
      s.position     = model->get_nodes().reference_position[i];
      s.displacement = model->displacement[i];
      s.velocity     = model->velocity[i];
      s.stress       = model->cauchy_stress[i];
      s.strain       = model->lagrangian_strain(i);
      s.von_mises    = von_mises(s.stress);
      s.damage       = model->damage(i);
      return s;
    }



    double
    PeridynamicProblem::kinetic_energy(const double dt) const
    {
      // The central difference keeps v^{n-1/2} and v^{n+1/2} apart; the
      // kinetic energy at t^n that it conserves with the potential energy
      // is m v^{n-1/2} . v^{n+1/2} / 2, the second velocity being the one
      // the next step will compute from the current forces.
      const NodeSet &nodes = model->get_nodes();
      const double   rho   = model->get_density();
      double         e     = 0;
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          Tensor<1, 3> next =
            model->velocity[i] + dt * model->force_density[i] / rho;
          if (initial.has_body_force && !body_acceleration.empty())
            next += dt * body_acceleration[i];
          for (unsigned int d = 0; d < 3; ++d)
            if (prescribed[i] & (1u << d))
              next[d] = model->velocity[i][d];
          e += 0.5 * rho * nodes.volume[i] * (model->velocity[i] * next);
        }
      return dealii::Utilities::MPI::sum(e, comm);
    }



    double
    PeridynamicProblem::strain_energy() const
    {
      const NodeSet &nodes = model->get_nodes();
      double         e     = 0;
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        e += nodes.volume[i] * model->strain_energy_density[i];
      return dealii::Utilities::MPI::sum(e + model->stabilization_energy(),
                                         comm);
    }



    double
    PeridynamicProblem::external_work() const
    {
      return dealii::Utilities::MPI::sum(work_external, comm);
    }



    namespace
    {
      constexpr unsigned int n_sample_values = 23;

      void
      pack(const IO::ProbeSample &s, double *v)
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

      IO::ProbeSample
      unpack(const double *v)
      {
        IO::ProbeSample s;
        unsigned int    c = 0;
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



    void
    PeridynamicProblem::write_output(const unsigned int step,
                                     const double       time,
                                     const double       dt,
                                     const double       wall_time)
    {
      dealii::TimerOutput::Scope scope(timer, "output");
      const NodeSet             &nodes = model->get_nodes();

      // Probes: the owner fills its rows, a sum brings them to rank 0.
      std::vector<double> local(probe_nodes.size() * n_sample_values, 0.);
      for (unsigned int p = 0; p < probe_nodes.size(); ++p)
        if (probe_nodes[p] < nodes.n_owned)
          pack(sample(probe_nodes[p]), &local[p * n_sample_values]);
      std::vector<double> gathered(local.size());
      dealii::Utilities::MPI::sum(local, comm, gathered);

      IO::StatisticsRow row;
      row.step                    = step;
      row.time                    = time;
      row.time_step               = dt;
      row.kinetic_energy          = kinetic_energy(dt);
      row.strain_energy           = strain_energy();
      row.external_work           = external_work();
      double        max_velocity  = 0;
      unsigned long damaged_nodes = 0;
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          max_velocity = std::max(max_velocity, model->velocity[i].norm());
          damaged_nodes += (model->damage(i) > 0);
        }
      row.max_velocity  = dealii::Utilities::MPI::max(max_velocity, comm);
      row.damaged_nodes = dealii::Utilities::MPI::sum(damaged_nodes, comm);
      row.broken_bonds  = failure.n_broken_bonds();
      fragments         = Damage::find_fragments(nodes,
                                         model->get_bonds(),
                                         failure.minimum_fragment_size,
                                         ghosts.get());
      row.fragments     = fragments.n_fragments;
      row.wall_time     = wall_time;

      const bool fields_now = (run.write_vtu || run.write_hdf5) &&
                              time >= next_field_time - 1e-9 * dt;
      if (fields_now)
        {
          write_fields(time);
          while (next_field_time <= time + 1e-9 * dt)
            next_field_time += std::max(run.field_output_interval, dt);
        }
      if (!root)
        return;
      for (unsigned int p = 0; p < probe_nodes.size(); ++p)
        probes.write(time, p, unpack(&gathered[p * n_sample_values]));
      statistics.write(row);
    }



    void
    PeridynamicProblem::write_fields(const double time)
    {
      const NodeSet      &nodes    = model->get_nodes();
      const unsigned int  n_values = 25; // 3 coordinates, 22 field values
      std::vector<double> local(nodes.n_owned * n_values);
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          const IO::ProbeSample s = sample(i);
          double               *v = &local[i * n_values];
          unsigned int          c = 0;
          for (unsigned int d = 0; d < 3; ++d)
            v[c++] = nodes.reference_position[i][d];
          for (unsigned int d = 0; d < 3; ++d)
            v[c++] = s.displacement[d];
          for (unsigned int d = 0; d < 3; ++d)
            v[c++] = s.velocity[d];
          const unsigned int pairs[6][2] = {
            {0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
          for (const auto &p : pairs)
            v[c++] = s.stress[p[0]][p[1]];
          v[c++] = s.von_mises;
          for (const auto &p : pairs)
            v[c++] = s.strain[p[0]][p[1]];
          v[c++] = model->material_state[i].equivalent_plastic_strain;
          v[c++] = s.damage;
          v[c++] = i < fragments.fragment_of_node.size() ?
                     fragments.fragment_of_node[i] :
                     0;
        }
      // Rank 0 receives the blocks in rank order, which is Morton order.
      const unsigned int n_ranks =
        dealii::Utilities::MPI::n_mpi_processes(comm);
      std::vector<int> counts(n_ranks), displacements(n_ranks);
      for (unsigned int r = 0; r < n_ranks; ++r)
        {
          displacements[r] = block_begin(nodes.n_global, r, n_ranks) * n_values;
          counts[r] = block_begin(nodes.n_global, r + 1, n_ranks) * n_values -
                      displacements[r];
        }
      std::vector<double> all(root ? nodes.n_global * n_values : 0);
      const int           ierr = MPI_Gatherv(local.data(),
                                   local.size(),
                                   MPI_DOUBLE,
                                   all.data(),
                                   counts.data(),
                                   displacements.data(),
                                   MPI_DOUBLE,
                                   0,
                                   comm);
      AssertThrowMPI(ierr);
      if (!root)
        return;
      std::vector<Point<3>> points(nodes.n_global);
      for (unsigned int i = 0; i < nodes.n_global; ++i)
        points[i] = Point<3>(all[i * n_values],
                             all[i * n_values + 1],
                             all[i * n_values + 2]);
      field_output->begin_frame(
        points,
        {"displacement_x", "displacement_y", "displacement_z", "velocity_x",
         "velocity_y",     "velocity_z",     "stress_xx",      "stress_yy",
         "stress_zz",      "stress_xy",      "stress_xz",      "stress_yz",
         "von_mises",      "strain_xx",      "strain_yy",      "strain_zz",
         "strain_xy",      "strain_xz",      "strain_yz",      "plastic_strain",
         "damage",         "fragment"});
      for (unsigned int i = 0; i < nodes.n_global; ++i)
        for (unsigned int c = 3; c < n_values; ++c)
          field_output->set(i, c - 3, all[i * n_values + c]);
      field_output->write_frame(time);
    }
  } // namespace PD
} // namespace perideal
