#ifndef perideal_time_integration_time_loop_h
#define perideal_time_integration_time_loop_h

#include <perideal/io/run_parameters.h>
#include <perideal/time_integration/explicit_problem.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

namespace perideal
{
  namespace TimeIntegration
  {
    /** What the loop did. */
    struct RunSummary
    {
      unsigned int n_steps   = 0;
      double       time      = 0;
      double       time_step = 0;
      bool         stable    = true;
      std::string  message;
    };

    /**
     * The one explicit time loop: chooses dt, prints the header items,
     * steps from 0 to the end time, writes output at the output interval
     * (and at the first and last step), prints progress, and stops with a
     * message if the problem reports an instability (after writing the
     * state it reached).
     */
    RunSummary
    run_time_loop(ExplicitProblem            &problem,
                  const IO::RunParameters    &run,
                  dealii::ConditionalOStream &pcout);
  } // namespace TimeIntegration
} // namespace perideal

#endif
