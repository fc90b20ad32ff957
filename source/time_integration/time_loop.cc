#include <perideal/time_integration/time_loop.h>

#include <deal.II/base/timer.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace perideal
{
  namespace TimeIntegration
  {
    namespace
    {
      std::string
      format_seconds(const double s)
      {
        std::ostringstream out;
        out << std::fixed << std::setprecision(s < 10 ? 2 : 1) << s << " s";
        return out.str();
      }
    } // namespace



    RunSummary
    run_time_loop(ExplicitProblem            &problem,
                  const IO::RunParameters    &run,
                  dealii::ConditionalOStream &pcout)
    {
      RunSummary summary;

      const double stable = problem.stable_time_step(pcout);
      const double dt     = run.time_step > 0 ?
                              run.time_step :
                              run.time_step_safety_factor * stable;
      pcout << "  time step              " << dt << " s ("
            << std::setprecision(3) << 100. * dt / stable
            << std::setprecision(6) << "% of the stable estimate"
            << (run.time_step > 0 ? ", from the input file" : "") << ")\n";
      if (dt > stable)
        pcout << "  warning: the time step exceeds the stable estimate; the "
                 "run will stop if it becomes unstable\n";

      const unsigned int n_steps =
        static_cast<unsigned int>(std::ceil(run.end_time / dt * (1 - 1e-12)));
      pcout << "  steps                  " << n_steps
            << " to t = " << n_steps * dt << " s\n"
            << std::endl;
      summary.time_step = dt;

      dealii::Timer wall;
      problem.initialize(dt);
      problem.write_output(0, 0., dt, wall.wall_time());
      double next_output = run.output_interval;

      double time = 0;
      for (unsigned int step = 1; step <= n_steps; ++step)
        {
          problem.advance(time, dt);
          time = step * dt;

          const StabilityReport report = problem.check_stability();
          const bool output_now        = step == n_steps || !report.stable ||
                                  time >= next_output - 1e-9 * dt;
          if (output_now)
            {
              problem.write_output(step, time, dt, wall.wall_time());
              while (next_output <= time + 1e-9 * dt)
                next_output += std::max(run.output_interval, dt);
            }
          summary.n_steps = step;
          summary.time    = time;
          if (!report.stable)
            {
              std::ostringstream msg;
              msg << "unstable at step " << step << ", t = " << time
                  << " s: " << report.message
                  << ". Likely cause: the time step dt = " << dt
                  << " s is too large (stable estimate " << stable
                  << " s) or the loading is too violent. Output up to this "
                     "step is kept.";
              summary.stable  = false;
              summary.message = msg.str();
              break;
            }

          if (run.progress_interval > 0 &&
              (step % run.progress_interval == 0 || step == n_steps))
            {
              const double elapsed = wall.wall_time();
              const double left    = elapsed / step * (n_steps - step);
              pcout << "step " << std::setw(7) << step
                    << "  t = " << std::scientific << std::setprecision(4)
                    << time << " s  dt = " << std::setprecision(3) << dt
                    << std::defaultfloat << std::setprecision(6) << " s  "
                    << std::fixed << std::setprecision(1) << std::setw(5)
                    << 100. * step / n_steps << "%" << std::defaultfloat
                    << std::setprecision(6) << "  elapsed "
                    << format_seconds(elapsed) << "  left "
                    << format_seconds(left) << std::endl;
            }
        }
      problem.finalize();
      return summary;
    }
  } // namespace TimeIntegration
} // namespace perideal
