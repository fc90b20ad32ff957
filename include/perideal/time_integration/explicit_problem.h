#ifndef perideal_time_integration_explicit_problem_h
#define perideal_time_integration_explicit_problem_h

#include <deal.II/base/conditional_ostream.h>

#include <cmath>
#include <string>

namespace perideal
{
  namespace TimeIntegration
  {
    /** Result of a stability check after a step. */
    struct StabilityReport
    {
      bool        stable = true;
      std::string message; ///< where and what, if not stable
    };

    /**
     * The speed above which a run counts as unstable: no solid under impact
     * moves at ten times its dilatational wave speed, and an unstable
     * explicit step gets there within a few dozen steps.
     */
    inline double
    runaway_speed(const double wave_speed)
    {
      return 10. * wave_speed;
    }

    /** Whether @p speed is non-finite or beyond runaway_speed(). */
    inline bool
    is_runaway(const double speed, const double wave_speed)
    {
      return !std::isfinite(speed) || speed > runaway_speed(wave_speed);
    }

    /**
     * What the common explicit time loop needs of a model (peridynamic,
     * finite element, or both coupled): the modified central difference
     * v^{n+1} = v^n + dt a^n, u^{n+1} = u^n + dt v^{n+1} is advanced by
     * advance(); the loop owns time, step size, output times, progress and
     * stability stops.
     */
    class ExplicitProblem
    {
    public:
      virtual ~ExplicitProblem() = default;

      /** One line per item describing the problem size for the header. */
      virtual std::string
      size_summary() const = 0;

      /**
       * Print the stable step estimates and return the step that the
       * automatic choice multiplies by the safety factor.
       */
      virtual double
      stable_time_step(dealii::ConditionalOStream &out) const = 0;

      /** Initial conditions and the forces at t = 0. */
      virtual void
      initialize(const double dt) = 0;

      /** Advance from @p time by @p dt (one step). */
      virtual void
      advance(const double time, const double dt) = 0;

      /** Check the state after a step (non-finite or runaway values). */
      virtual StabilityReport
      check_stability() const = 0;

      /** Write probes, statistics and fields at an output step. */
      virtual void
      write_output(const unsigned int step,
                   const double       time,
                   const double       dt,
                   const double       wall_time) = 0;

      /** Called once after the last step (closing series files). */
      virtual void
      finalize()
      {}
    };
  } // namespace TimeIntegration
} // namespace perideal

#endif
