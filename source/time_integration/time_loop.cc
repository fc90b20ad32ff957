#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/time_integration/energy_check.h>
#include <perideal/time_integration/stop_request.h>
#include <perideal/time_integration/time_loop.h>

#include <deal.II/base/timer.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace perideal
{
  namespace TimeIntegration
  {
    namespace
    {
      /** Steps between complete failure checks (every bond, also those
       * that cannot break) besides the output steps: the overlap warning
       * comes at most this many steps late. */
      constexpr unsigned int complete_failure_check_interval = 10;

      std::string
      format_seconds(const double s)
      {
        std::ostringstream out;
        out << std::fixed << std::setprecision(s < 10 ? 2 : 1) << s << " s";
        return out.str();
      }

      /** Steps of dt to the end time: the last one shortened if dt does
       * not divide it (beyond round-off). */
      struct Schedule
      {
        unsigned int n_steps = 0;
        double       dt      = 0;
        double       last_dt = 0;

        Schedule(const double end_time, const double step)
          : dt(step)
        {
          n_steps =
            static_cast<unsigned int>(std::ceil(end_time / dt * (1 - 1e-12)));
          last_dt = end_time - (n_steps - 1) * dt;
          if (last_dt >= dt * (1 - 1e-9))
            last_dt = dt;
        }

        double
        step_size(const unsigned int step) const
        {
          return step == n_steps ? last_dt : dt;
        }

        /** Time after @p step steps from @p start: the end time exactly
         * after a shortened last one. */
        double
        time(const unsigned int step,
             const double       start,
             const double       end_time) const
        {
          return (step == n_steps && last_dt != dt) ? end_time :
                                                      start + step * dt;
        }
      };
    } // namespace



    void
    TimeLoopParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      const TimeLoopParameters defaults;
      prm.enter_subsection("Simulation");
      prm.declare_entry("End time",
                        Base::to_string(defaults.end_time),
                        Double(),
                        "End time [s], > 0. The last step is shortened so "
                        "that the run ends exactly there.");
      prm.declare_entry("Time step",
                        Base::to_string(defaults.time_step),
                        Double(),
                        "Time step [s]. 0 chooses Time step safety factor "
                        "times the stable estimate printed at start-up; a "
                        "negative value is an error.");
      prm.declare_entry("Time step safety factor",
                        Base::to_string(defaults.time_step_safety_factor),
                        Double(),
                        "Fraction (0, 1] of the stable step used when Time "
                        "step = 0.");
      prm.declare_entry(
        "Energy tolerance",
        Base::to_string(defaults.energy_tolerance),
        Double(),
        "The run stops as unstable (exit code 2) when kinetic plus strain "
        "energy minus external work grows above its lowest value so far by "
        "more than this fraction of the energy in play; checked every step. "
        "Breaking bonds moves the balance by less than 1% of the energy in "
        "play in the runs measured (doc/studies), an instability by orders "
        "of magnitude within a few steps. 0 switches the check off.");
      prm.declare_entry(
        "Fixed time step above the estimate",
        "warn",
        Selection("warn|stop"),
        "With an input Time step: what happens when broken bonds lower the "
        "stable estimate below it (the automatic step, Time step = 0, follows "
        "the estimate down instead): warn once, or stop with exit code 2.");
      prm.leave_subsection();

      prm.enter_subsection("Output");
      prm.declare_entry("Interval",
                        Base::to_string(defaults.output_interval),
                        Double(0),
                        "Simulated time between output steps [s] (probes, "
                        "statistics, fields). 0: every step.");
      prm.declare_entry("Field interval",
                        Base::to_string(defaults.field_output_interval),
                        Double(0),
                        "Simulated time between field outputs [s]; fields "
                        "are written at the first output step at or after "
                        "each multiple. 0: at every output step.");
      prm.declare_entry("Progress interval",
                        Base::to_string(defaults.progress_interval),
                        Integer(0),
                        "Steps between progress lines on screen; 0: none.");
      prm.declare_entry(
        "Checkpoint interval",
        Base::to_string(defaults.checkpoint_interval),
        Double(0),
        "Simulated time between checkpoints [s] (Directory/checkpoints, "
        "resumed by perideal --restart Directory file.prm); written at the "
        "first step at or after each multiple, and at the end. 0: none by "
        "simulated time.");
      prm.declare_entry(
        "Checkpoint wall time",
        Base::to_string(defaults.checkpoint_wall_time),
        Double(0),
        "Wall time between checkpoints [s]; 0: none by wall time. SIGTERM "
        "or SIGINT always write one at the next step and end the run with "
        "exit code 3.");
      prm.declare_entry("Checkpoints to keep",
                        Base::to_string(defaults.checkpoints_to_keep),
                        Integer(1),
                        "The newest checkpoints kept; older ones are deleted "
                        "once a new one is complete.");
      prm.leave_subsection();
    }



    void
    TimeLoopParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Simulation");
      end_time                = prm.get_double("End time");
      time_step               = prm.get_double("Time step");
      time_step_safety_factor = prm.get_double("Time step safety factor");
      energy_tolerance        = prm.get_double("Energy tolerance");
      stop_on_fixed_step_above_estimate =
        prm.get("Fixed time step above the estimate") == "stop";
      prm.leave_subsection();
      require(energy_tolerance >= 0 && energy_tolerance < 1,
              "Simulation/Energy tolerance",
              "must lie in [0, 1); 0 switches the check off");
      require(end_time > 0, "Simulation/End time", "must be positive");
      require(time_step >= 0,
              "Simulation/Time step",
              "must be positive, or 0 for the automatic choice");
      require(time_step == 0 || end_time / time_step <= 1e9,
              "Simulation/Time step",
              "gives more than 1e9 steps to the End time");
      require(time_step_safety_factor > 0 && time_step_safety_factor <= 1,
              "Simulation/Time step safety factor",
              "must lie in (0, 1]");

      prm.enter_subsection("Output");
      output_interval       = prm.get_double("Interval");
      field_output_interval = prm.get_double("Field interval");
      progress_interval     = prm.get_integer("Progress interval");
      checkpoint_interval   = prm.get_double("Checkpoint interval");
      checkpoint_wall_time  = prm.get_double("Checkpoint wall time");
      checkpoints_to_keep   = prm.get_integer("Checkpoints to keep");
      prm.leave_subsection();
    }



    namespace
    {
      /** Whether a checkpoint is due after this step, agreed by all
       * processes in one reduction: a stop request (a signal on any
       * process) or the wall time since the last one (rank 0's clock). */
      struct CheckpointRequest
      {
        bool signal    = false;
        bool wall_time = false;
      };

      CheckpointRequest
      agree_on_checkpoint(const TimeLoopParameters &parameters,
                          const double              wall_since_last,
                          const MPI_Comm            comm)
      {
        const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
        const int  local[2] = {StopRequest::pending() != 0 ? 1 : 0,
                              root && parameters.checkpoint_wall_time > 0 &&
                                  wall_since_last >=
                                    parameters.checkpoint_wall_time ?
                                 1 :
                                 0};
        int global[2];
        dealii::Utilities::MPI::max(dealii::ArrayView<const int>(local, 2),
                                    comm,
                                    dealii::ArrayView<int>(global, 2));
        return {global[0] != 0, global[1] != 0};
      }
    } // namespace



    RunSummary
    run_time_loop(Integrator                 &integrator,
                  const TimeLoopParameters   &parameters,
                  Observer                   &observer,
                  dealii::ConditionalOStream &pcout)
    {
      RunSummary summary;
      LoopState  state;

      state.stable = std::numeric_limits<double>::max();
      for (Region *region : integrator.get_regions())
        state.stable = std::min(state.stable, region->stable_time_step(pcout));
      const bool automatic = parameters.time_step == 0;
      state.dt = automatic ? parameters.time_step_safety_factor * state.stable :
                             parameters.time_step;
      const double end_time = parameters.end_time;
      state.initial_dt      = state.dt;
      state.schedule_end    = end_time;
      state.logged_dt       = state.dt;
      state.next_output     = parameters.output_interval;
      state.next_checkpoint = parameters.checkpoint_interval;

      dealii::Timer wall;
      integrator.request_strain_energy();
      integrator.initialize(state.dt);
      // A motion prescribed in every component has no dynamics of its own:
      // nothing to go unstable, and its balance holds only to the reaction
      // work's first order in dt.
      const bool          free_motion = integrator.n_free_components() > 0;
      std::vector<double> masses, wave_speeds;
      for (Region *region : integrator.get_regions())
        {
          masses.push_back(integrator.total_mass(*region));
          wave_speeds.push_back(region->wave_speed());
        }
      EnergyCheck energy_check(free_motion ? parameters.energy_tolerance : 0.,
                               EnergyCheck::minimum_scale(masses, wave_speeds));
      if (!free_motion && parameters.energy_tolerance > 0)
        pcout << "  energy check off: every component is prescribed\n";

      // Steps of dt from t_base (the time of the last change of the step):
      // a run that keeps its step has the times k dt of one schedule.
      const bool resumed = observer.restore_checkpoint(state);
      if (resumed)
        {
          integrator.resume(state.time, state.previous_dt);
          energy_check.set_history(state.energy);
          // A new end time: the steps from here are planned again.
          if (state.schedule_end != end_time)
            {
              state.t_base       = state.time;
              state.step_base    = state.step;
              state.schedule_end = end_time;
            }
          summary.largest_energy_growth = state.largest_energy_growth;
          // A restart may change the intervals: the output and checkpoint
          // times from here are the multiples of this run's ones (for
          // unchanged intervals, the times the checkpoint holds).
          const double tolerance     = state.time + 1e-9 * state.dt;
          auto         next_multiple = [&](const double interval) {
            return interval > 0 ?
                             interval * (std::floor(tolerance / interval) + 1) :
                             0.;
          };
          state.next_output = next_multiple(parameters.output_interval);
          state.next_fields = next_multiple(parameters.field_output_interval);
          state.next_checkpoint = next_multiple(parameters.checkpoint_interval);
        }
      Schedule schedule(end_time - state.t_base, state.dt);
      if (resumed && state.time >= end_time * (1 - 1e-12))
        {
          std::ostringstream msg;
          msg << "the checkpoint is at t = " << state.time
              << " s, at or after Simulation/End time = " << end_time
              << " s: nothing to do; an End time beyond " << state.time
              << " s continues the run";
          throw std::runtime_error(msg.str());
        }

      pcout << "  time step              " << state.dt << " s ("
            << std::setprecision(3) << 100. * state.dt / state.stable
            << std::setprecision(6) << "% of the stable estimate"
            << (automatic ? "" : ", from the input file") << ")\n";
      if (state.dt > state.stable)
        pcout << "  warning: the time step exceeds the stable estimate; "
              << (energy_check.active() ?
                    "the run will stop if it becomes unstable\n" :
                    "with the energy check off (Simulation/Energy tolerance "
                    "= 0) an instability is caught only by a speed above "
                    "ten times the wave speed or a value that is not "
                    "finite\n");
      if (resumed)
        pcout << "  resumed                at step " << state.step
              << ", t = " << state.time << " s\n";
      pcout << "  steps                  " << state.step_base + schedule.n_steps
            << " to t = " << end_time << " s";
      if (schedule.last_dt != state.dt)
        pcout << " (the last one shortened to " << schedule.last_dt << " s)";
      pcout << "\n" << std::endl;
      summary.time_step = state.initial_dt;

      // Output steps: the first, the first at or after every multiple of
      // the interval, and the last; fields likewise at their own interval.
      const double wall_before = state.wall_time;
      auto         elapsed = [&]() { return wall_before + wall.wall_time(); };
      auto         output =
        [&](const unsigned int step, const double time, const double step_dt) {
          const bool fields = time >= state.next_fields - 1e-9 * step_dt;
          observer.write_output(step, time, step_dt, elapsed(), fields);
          if (fields)
            while (state.next_fields <= time + 1e-9 * step_dt)
              state.next_fields +=
                std::max(parameters.field_output_interval, step_dt);
        };
      if (!resumed)
        {
          if (energy_check.active())
            energy_check.exceeded(integrator.energy_balance(state.dt));
          output(0, 0., state.dt);
        }

      double             last_checkpoint_wall = wall.wall_time();
      const double       time_at_start        = state.time;
      const unsigned int first_step           = state.step + 1;
      for (unsigned int step = first_step;; ++step)
        {
          const unsigned int k       = step - state.step_base;
          const bool         last    = k == schedule.n_steps;
          const double       step_dt = schedule.step_size(k);
          // An output step ahead, or the energy check: the regions
          // evaluate their strain energy with the forces of this step, not
          // in a pass of its own.
          const double time_after = schedule.time(k, state.t_base, end_time);
          const bool   output_ahead =
            last || time_after >= state.next_output - 1e-9 * step_dt;
          const bool exact_energy = output_ahead || step == first_step ||
                                    step % EnergyCheck::exact_interval == 0;
          if (output_ahead || energy_check.active())
            integrator.request_strain_energy(exact_energy);
          // Bonds that cannot break (a coupling's overlap) are tested for
          // the output's figures and, for the warning, every few steps.
          if (output_ahead || step % complete_failure_check_interval == 0)
            integrator.request_complete_failure_check();
          StabilityReport report = integrator.advance(state.time, step_dt);
          state.time             = time_after;
          const double time      = state.time;
          bool         energy_exceeded = false;
          if (report.stable && energy_check.active() &&
              (exact_energy ||
               energy_check.suspects(integrator.energy_balance(step_dt, true))))
            energy_exceeded =
              energy_check.exceeded(integrator.energy_balance(step_dt));
          summary.largest_energy_growth =
            std::max(summary.largest_energy_growth,
                     energy_check.relative_growth());
          if (energy_exceeded)
            {
              std::ostringstream msg;
              msg << "kinetic plus strain energy minus external work grew by "
                  << 100. * energy_check.relative_growth()
                  << "% of the energy in play (Simulation/Energy tolerance = "
                  << 100. * parameters.energy_tolerance
                  << "%); the fastest node is "
                  << describe_fastest_node(integrator.get_regions(),
                                           integrator.get_communicator());
              report.stable  = false;
              report.message = msg.str();
            }

          // Broken bonds may have made families stiffer: the automatic
          // step follows the regions' estimate down; a fixed one is
          // reported or stopped.
          double ratio = 1;
          for (Region *region : integrator.get_regions())
            ratio = std::min(ratio, region->stable_time_step_ratio());
          const double estimate = ratio * state.stable;
          if (report.stable && !last && automatic &&
              parameters.time_step_safety_factor * estimate < state.dt)
            {
              state.dt        = parameters.time_step_safety_factor * estimate;
              schedule        = Schedule(end_time - time, state.dt);
              state.t_base    = time;
              state.step_base = step;
              ++state.n_step_changes;
              if (state.dt < 0.95 * state.logged_dt)
                {
                  pcout << "step " << step << ", t = " << time
                        << " s: broken bonds lowered the stable estimate to "
                        << estimate << " s (" << std::setprecision(3)
                        << 100. * ratio << std::setprecision(6)
                        << "% of the initial); time step now " << state.dt
                        << " s" << std::endl;
                  state.logged_dt = state.dt;
                }
            }
          else if (report.stable && !automatic && estimate < state.dt &&
                   estimate < state.stable)
            {
              // The stop's message gets the step and time from the report.
              std::ostringstream msg;
              msg << "broken bonds lowered the stable estimate to " << estimate
                  << " s, below the input Simulation/Time step = " << state.dt
                  << " s";
              if (parameters.stop_on_fixed_step_above_estimate)
                {
                  report.stable = false;
                  report.message =
                    msg.str() +
                    " (Simulation/Fixed time step above the estimate = stop)";
                }
              else if (!state.fixed_warned)
                {
                  pcout << "warning: at step " << step << ", t = " << time
                        << " s, " << msg.str()
                        << (energy_check.active() ?
                              "; the energy check watches the run" :
                              "; the energy check is off (Simulation/Energy "
                              "tolerance = 0)")
                        << " (Time step = 0 follows the estimate)" << std::endl;
                  state.fixed_warned = 1;
                }
            }

          const bool output_now = last || !report.stable ||
                                  time >= state.next_output - 1e-9 * step_dt;
          if (output_now)
            {
              output(step, time, step_dt);
              while (state.next_output <= time + 1e-9 * step_dt)
                state.next_output +=
                  std::max(parameters.output_interval, step_dt);
            }
          state.step      = step;
          summary.n_steps = step;
          summary.time    = time;
          if (!report.stable)
            {
              std::ostringstream msg;
              msg << "unstable at step " << step << ", t = " << time
                  << " s: " << report.message << ". Likely cause: ";
              if (step_dt > estimate)
                msg << "the time step dt = " << step_dt
                    << " s is too large (stable estimate " << estimate
                    << " s) or the loading is too violent";
              else
                // The estimates leave out what damps (it lowers the stable
                // step) and the zero-energy control's stiffness.
                msg << "not the time step as such (dt = " << step_dt
                    << " s is within the stable estimate " << estimate
                    << " s, which leaves out damping and the zero-energy "
                       "control): a large Finite elements/Stiffness damping "
                       "or Bulk viscosity, a large Peridynamics/"
                       "Stabilization coefficient, or a too violent loading"
                    << (parameters.energy_tolerance < 1e-6 ?
                          "; or Simulation/Energy tolerance = " +
                            Base::to_string(parameters.energy_tolerance) +
                            " is below the balance's round-off" :
                          std::string());
              msg << ". Output up to this step is kept.";
              summary.stable  = false;
              summary.message = msg.str();
              break;
            }

          // Checkpoints at their interval, at the end, after their wall
          // time, and on request; only of a stable state.
          const bool by_interval =
            parameters.checkpoint_interval > 0 &&
            (last || time >= state.next_checkpoint - 1e-9 * step_dt);
          const CheckpointRequest request =
            agree_on_checkpoint(parameters,
                                wall.wall_time() - last_checkpoint_wall,
                                integrator.get_communicator());
          if (by_interval || request.signal || request.wall_time)
            {
              while (parameters.checkpoint_interval > 0 &&
                     state.next_checkpoint <= time + 1e-9 * step_dt)
                state.next_checkpoint +=
                  std::max(parameters.checkpoint_interval, step_dt);
              state.largest_energy_growth = summary.largest_energy_growth;
              state.energy                = energy_check.get_history();
              state.previous_dt           = step_dt;
              state.wall_time             = elapsed();
              observer.write_checkpoint(state);
              last_checkpoint_wall = wall.wall_time();
              ++summary.n_checkpoints;
              const bool limit =
                parameters.stop_after_checkpoints > 0 &&
                summary.n_checkpoints >= parameters.stop_after_checkpoints;
              if (!last && (request.signal || limit))
                {
                  summary.stopped = true;
                  summary.stop_reason =
                    request.signal ?
                      "a stop signal (SIGTERM or SIGINT)" :
                      "--stop-after " +
                        std::to_string(parameters.stop_after_checkpoints);
                  break;
                }
            }

          if (parameters.progress_interval > 0 &&
              (step % parameters.progress_interval == 0 || last))
            {
              // The rate of this run's own steps (a restart's too).
              const double seconds = wall.wall_time();
              const double done    = time / end_time;
              const double share =
                (time - time_at_start) / (end_time - time_at_start);
              const double left = seconds / share * (1 - share);
              pcout << "step " << std::setw(7) << step
                    << "  t = " << std::scientific << std::setprecision(4)
                    << time << " s  dt = " << std::setprecision(3) << step_dt
                    << std::defaultfloat << std::setprecision(6) << " s  "
                    << std::fixed << std::setprecision(1) << std::setw(5)
                    << 100. * done << "%" << std::defaultfloat
                    << std::setprecision(6) << "  elapsed "
                    << format_seconds(elapsed()) << "  left "
                    << format_seconds(left) << std::endl;
            }
          if (last)
            break;
        }
      summary.n_step_changes  = state.n_step_changes;
      summary.final_time_step = state.dt;
      return summary;
    }
  } // namespace TimeIntegration
} // namespace perideal
