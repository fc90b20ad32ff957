#ifndef perideal_time_integration_time_loop_h
#define perideal_time_integration_time_loop_h

#include <perideal/time_integration/integrator.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/parameter_handler.h>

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
       * play, that stops the run as unstable (EnergyCheck); 0: no check. */
      double energy_tolerance = 0.01;
      /** With an input step: stop (true) or warn once (false) when broken
       * bonds lower the stable estimate below it. */
      bool stop_on_fixed_step_above_estimate = false;
      /** Simulated time between output steps [s]; 0 means every step. */
      double output_interval = 0;
      /** Simulated time between field outputs [s]; 0: every output step. */
      double field_output_interval = 0;
      /** Steps between progress lines on screen; 0 switches them off. */
      unsigned int progress_interval = 100;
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
    };

    /**
     * The one explicit time loop: chooses dt (the smallest estimate of all
     * regions times the safety factor, or the input step), prints it,
     * steps from 0 to exactly the end time (the last step shortened if dt
     * does not divide it), hands the output steps (the first, every output
     * interval, the last) to @p observer with the field times marked,
     * prints progress, and stops with a message when the state becomes
     * unstable, after writing the state it reached.
     */
    RunSummary
    run_time_loop(Integrator                 &integrator,
                  const TimeLoopParameters   &parameters,
                  Observer                   &observer,
                  dealii::ConditionalOStream &pcout);
  } // namespace TimeIntegration
} // namespace perideal

#endif
