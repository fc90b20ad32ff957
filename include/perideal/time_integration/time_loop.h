#ifndef perideal_time_integration_time_loop_h
#define perideal_time_integration_time_loop_h

#include <perideal/time_integration/energy_check.h>
#include <perideal/time_integration/integrator.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>

#include <cstdint>
#include <string>

namespace perideal
{
  namespace TimeIntegration
  {
    /**
     * How long and with which step the loop runs, and when it reports:
     * "Simulation/End time", "Time step", "Time step safety factor",
     * "Energy tolerance" and
     * "Output/Interval", "Field interval", "Progress interval".
     */
    struct TimeLoopParameters
    {
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** End time [s]. */
      double end_time = 1e-6;
      /** Time step [s]; 0 means safety factor times the stable estimate. */
      double time_step = 0;
      /** Fraction of the stable step used when Time step = 0. */
      double time_step_safety_factor = 0.5;
      /** Growth of the energy balance, as a fraction of the energy in
       * play, that stops the run as unstable (EnergyCheck); 0: no check.
       * The default is justified in doc/studies/README.md. */
      double energy_tolerance = 0.05;
      /** With an input step: stop (true) or warn once (false) when broken
       * bonds lower the stable estimate below it. */
      bool stop_on_fixed_step_above_estimate = false;
      /** Simulated time between output steps [s]; 0 means every step. */
      double output_interval = 0;
      /** Simulated time between field outputs [s]; 0: every output step. */
      double field_output_interval = 0;
      /** Steps between progress lines on screen; 0 switches them off. */
      unsigned int progress_interval = 100;
      /** Simulated time between checkpoints [s]; 0: none by time. */
      double checkpoint_interval = 0;
      /** Wall time between checkpoints [s] (decided on rank 0); 0: none. */
      double checkpoint_wall_time = 1800;
      /** Checkpoints kept (the newest); older ones are deleted. */
      unsigned int checkpoints_to_keep = 2;
      /** Stop (exit code 3) after writing this many checkpoints in this
       * run; 0: no limit. Set by the command line (--stop-after). */
      unsigned int stop_after_checkpoints = 0;

      /** Whether any checkpoint is written. */
      bool
      checkpoints() const
      {
        return checkpoint_interval > 0 || checkpoint_wall_time > 0;
      }
    };

    /**
     * Everything the loop knows between two steps: with the regions' state
     * it is what a checkpoint holds, and a run that starts from it takes
     * the same steps as the one that wrote it.
     */
    struct LoopState
    {
      /** Steps done and the time reached. */
      unsigned int step = 0;
      double       time = 0;
      /** The current step size, the first one and the initial stable
       * estimate. */
      double dt         = 0;
      double initial_dt = 0;
      double stable     = 0;
      /** The schedule: steps of dt from t_base (reached at step_base) to
       * schedule_end. */
      double       t_base       = 0;
      unsigned int step_base    = 0;
      double       schedule_end = 0;
      /** Next output, field and checkpoint times. */
      double next_output     = 0;
      double next_fields     = 0;
      double next_checkpoint = 0;
      /** The step last reported in the log, and the fixed-step warning. */
      double               logged_dt             = 0;
      std::uint8_t         fixed_warned          = 0;
      unsigned int         n_step_changes        = 0;
      double               largest_energy_growth = 0;
      EnergyCheck::History energy;
      /** The integrator's previous step (the kick averages it). */
      double previous_dt = 0;
      /** Wall time of the run so far, earlier segments included [s]. */
      double wall_time = 0;
    };

    /** What receives the output steps the loop schedules. */
    class Observer
    {
    public:
      virtual ~Observer() = default;

      /** Probes and statistics at an output step, and the fields if
       * @p fields (collective). */
      virtual void
      write_output(const unsigned int step,
                   const double       time,
                   const double       dt,
                   const double       wall_time,
                   const bool         fields) = 0;

      /** Write a checkpoint of the state after step @p state.step
       * (collective). */
      virtual void
      write_checkpoint(const LoopState & /*state*/)
      {}

      /** A restart: after Integrator::initialize(), replace the regions'
       * state by the checkpoint's, fill @p state and return true; false if
       * the run starts from the initial conditions (collective). */
      virtual bool
      restore_checkpoint(LoopState & /*state*/)
      {
        return false;
      }
    };

    /** What the loop did. */
    struct RunSummary
    {
      unsigned int n_steps   = 0;
      double       time      = 0;
      double       time_step = 0;
      bool         stable    = true;
      std::string  message;
      /** Largest growth of the energy balance seen by the energy check,
       * as a fraction of the energy in play (0 without the check). */
      double largest_energy_growth = 0;
      /** How often the automatic step followed the estimate down, and
       * the step at the end. */
      unsigned int n_step_changes  = 0;
      double       final_time_step = 0;
      /** Checkpoints written by this run; whether it stopped after one
       * (a signal or --stop-after) before the end time, and why. */
      unsigned int n_checkpoints = 0;
      bool         stopped       = false;
      std::string  stop_reason;
    };

    /**
     * The one explicit time loop: chooses dt (the smallest estimate of all
     * regions times the safety factor, or the input step), prints it,
     * steps from 0 to exactly the end time (the last step shortened if dt
     * does not divide it), hands the output steps (the first, every output
     * interval, the last) to @p observer with the field times marked,
     * prints progress, and stops with a message when the state becomes
     * unstable, after writing the state it reached. Checkpoints go to
     * @p observer at their interval, after their wall time, at the end,
     * and when a stop was requested (a signal: the run then ends after
     * it); a restart resumes from the observer's checkpoint.
     */
    RunSummary
    run_time_loop(Integrator                 &integrator,
                  const TimeLoopParameters   &parameters,
                  Observer                   &observer,
                  dealii::ConditionalOStream &pcout);
  } // namespace TimeIntegration
} // namespace perideal

#endif
