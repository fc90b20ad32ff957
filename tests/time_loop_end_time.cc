// The time loop ends exactly at the end time, and the shortened last step
// keeps the central difference consistent. Expected values:
// - with an automatic step (safety factor x stable estimate) that does not
//   divide the end time, the last output time equals the end time to the
//   bit, every step but the last has the same dt, the last is shorter, and
//   the steps add up to the end time;
// - a free body under a uniform body force g translates rigidly; with half
//   step velocities v^{n+1/2} = g (t^{n+1/2} + dt/2) (the scheme's initial
//   velocity is v^{-1/2} = 0), the last kick (dt + dt_last)/2 gives
//   v = g (T - dt_last/2 + dt/2) exactly, where a kick of dt_last alone
//   would give g T (a relative error of (dt - dt_last)/(2T), about 1e-2
//   here);
// - an end time that is a multiple of the input step gets no shortened
//   step.

#include <deal.II/base/mpi.h>

#include "tests.h"

using namespace dealii;
using namespace perideal;

namespace
{
  struct Recorder : TimeIntegration::Observer
  {
    std::vector<double> times, steps;
    void
    write_output(const unsigned int,
                 const double time,
                 const double dt,
                 const double,
                 const bool) override
    {
      times.push_back(time);
      steps.push_back(dt);
    }
  };

  const std::string scene = R"(
    subsection Geometry
      set Box upper corner = 0.006, 0.004, 0.004
      set Subdivisions = 6, 4, 4
    end
    subsection Body force
      set Acceleration = 1e5; 0; 0
    end
    subsection Output
      set Directory = out
      set Field formats = none
    end
  )";
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  ConditionalOStream quiet(std::cout, false);

  {
    ParameterHandler prm;
    perideal_tests::parse_from_string(
      prm, scene + "subsection Simulation\n set End time = 1.2345e-6\nend\n");
    perideal_tests::QuietProblem quiet_problem(prm);
    Recorder                     recorder;
    const auto                   summary = TimeIntegration::run_time_loop(
      quiet_problem.problem->integrator(), quiet_problem.run, recorder, quiet);
    const double T       = 1.2345e-6;
    const double dt      = recorder.steps.front();
    const double dl      = recorder.steps.back();
    double       sum     = 0;
    bool         uniform = true;
    for (unsigned int k = 1; k < recorder.steps.size(); ++k)
      {
        sum += recorder.steps[k];
        uniform = uniform &&
                  (k + 1 == recorder.steps.size() || recorder.steps[k] == dt);
      }
    perideal_tests::check(recorder.times.back() == T && summary.time == T,
                          "automatic step: the last output time is the end "
                          "time exactly");
    perideal_tests::check(uniform && dl < dt && dl > 0,
                          "every step but the last has dt, the last is "
                          "shorter");
    perideal_tests::check(std::abs(sum - T) <= 1e-14 * T,
                          "the steps add up to the end time");

    const auto  &model = quiet_problem.problem->get_model();
    const double exact = 1e5 * (T - 0.5 * dl + 0.5 * dt);
    std::cout << "dt = " << dt << " s, last step " << dl
              << " s; a kick of dt_last alone would be off by "
              << (dt - dl) / (2 * T) << " (relative)" << std::endl;
    double worst = 0;
    for (unsigned int i = 0; i < model.get_nodes().n_owned; ++i)
      worst = std::max(worst, std::abs(model.velocity[i][0] - exact) / exact);
    perideal_tests::check(worst < 1e-10,
                          "uniform acceleration: v = g (T - dt_last/2 + "
                          "dt/2) after the shortened step",
                          std::to_string(worst));
  }

  {
    ParameterHandler prm;
    perideal_tests::parse_from_string(
      prm,
      scene + "subsection Simulation\n set End time = 1e-6\n"
              " set Time step = 2.5e-8\nend\n");
    perideal_tests::QuietProblem quiet_problem(prm);
    Recorder                     recorder;
    TimeIntegration::run_time_loop(quiet_problem.problem->integrator(),
                                   quiet_problem.run,
                                   recorder,
                                   quiet);
    bool same = true;
    for (const double s : recorder.steps)
      same = same && s == 2.5e-8;
    perideal_tests::check(same && recorder.steps.size() == 41,
                          "a multiple of the input step: 40 full steps");
  }
}
