// Energy conservation and the stable step of the finite element side, on a
// small free bar (6 x 1 x 1 Q2 cells, the middle ones refined once, so
// hanging nodes take part).
// - Energy: undamped free vibration from an initial displacement in the
//   first free-free mode shape for 20,000 steps at 90% of the stable step.
//   For a linear body the central difference conserves
//   1/2 v^{n-1/2} M v^{n+1/2} + 1/2 u^n K u^n exactly (the kinetic energy
//   of statistics.csv is this product), so the total may drift only by
//   round-off; the St. Venant-Kirchhoff body is conserved to O(dt^2)
//   (acceptance: within 0.1% of the initial value).
// - Stability: the central difference is stable iff dt < 2 / omega_max;
//   the printed estimate is 2 / omega_max from the Lanczos process (the
//   largest Ritz value of M^-1 K plus its residual). 10% above
//   it the run must stop with the time loop's "unstable" message, 90% of
//   it must run stably (from a rough initial velocity that excites the
//   highest mode). The estimate is within 0.1% below the critical step:
//   100% of it runs stably, 101% stops (the power iteration's estimate,
//   from below omega_max, failed the first).
// - Tractions: a free bar pulled by 1 MPa on the face x = 0.06 (boundary
//   id 1) and by 1 MPa in -x on the face x = 0 (selected by region). For
//   a linear body with constant loads the central difference conserves
//   the discrete energy minus the load's work F . u, so kinetic plus
//   strain energy must equal the external work (to 1e-6 relative here),
//   and the work must be positive (the loads do stretch the bar). The same
//   with both loads ramped from zero.
// - Body force: the same free bar under b = (t / 3.1e-5) 1e6 (x - 0.03) /
//   0.03 m/s^2 in x, which grows and stretches the bar with no net force.
//   Its work is the trapezoid of the step's two ends, and the kinetic
//   energy takes the body force of its own time: energy equals work to
//   1e-6 (the body force of the steps' starts alone fails).
#include <perideal/time_integration/time_loop.h>

#include <deal.II/base/conditional_ostream.h>

#include "fem_bar_common.h"
#include "tests.h"

#include <filesystem>
#include <memory>

using namespace perideal_tests;

namespace
{
  const std::string base =
    "subsection Simulation\n set Model = fem\n end\n"
    "subsection Geometry\n set Box lower corner = 0, 0, 0\n"
    " set Box upper corner = 0.06, 0.01, 0.01\n"
    " set Subdivisions = 6, 1, 1\nend\n"
    "subsection Material\n set Density = 2710\n set Young's modulus = 69e9\n"
    " set Poisson's ratio = 0.33\nend\n"
    "subsection Finite elements\n set Polynomial degree = 2\n"
    " set Refinement boxes = 0.02,0,0,0.04,0.01,0.01\n"
    " set Box refinements = 1\nend\n"
    "subsection Output\n set Directory = dynamics_output\n"
    " set Field formats = none\n set Progress interval = 0\n"
    " set Print timing summary = false\nend\n";

  /** The bar of @p base with @p extra parameters: its run parameters and
   * its problem, with a timer that prints nothing. */
  struct Bar
  {
    explicit Bar(const std::string &extra)
      : timer(MPI_COMM_WORLD,
              std::cout,
              dealii::TimerOutput::never,
              dealii::TimerOutput::wall_times)
      , quiet(std::cout, false)
    {
      read_parameters(prm, base + extra);
      run.parse_parameters(prm);
      std::filesystem::create_directories(run.output_directory);
      problem = std::make_unique<perideal_tests::FEProblem>(prm, timer);
    }

    dealii::ParameterHandler                   prm;
    perideal_tests::RunParameters              run;
    dealii::TimerOutput                        timer;
    dealii::ConditionalOStream                 quiet;
    std::unique_ptr<perideal_tests::FEProblem> problem;
  };

  double
  energy_drift(const std::string &law)
  {
    Bar          bar("subsection Finite elements\n set Material law = " + law +
            "\nend\n"
                     "subsection Initial conditions\n"
                     " set Displacement = 1e-5*cos(pi*x/0.06); 0; 0\n"
                     " set Function constants = pi=3.141592653589793\nend\n");
    auto        &problem = *bar.problem;
    const double dt      = 0.9 * problem.stable_time_step(bar.quiet);
    problem.initialize(dt);
    const double e0    = problem.kinetic_energy(dt) + problem.strain_energy();
    double       drift = 0;
    for (unsigned int step = 1; step <= 20000; ++step)
      {
        problem.advance((step - 1) * dt, dt);
        if (step % 100 == 0)
          drift = std::max(drift,
                           std::abs(problem.kinetic_energy(dt) +
                                    problem.strain_energy() -
                                    problem.external_work() - e0) /
                             e0);
      }
    std::cout << "energy, " << law << ": 20000 steps of " << dt
              << " s, largest relative change of the total " << drift
              << std::endl;
    return drift;
  }

  perideal::TimeIntegration::RunSummary
  run_at(const double fraction, double &stable)
  {
    Bar                            bar("subsection Initial conditions\n"
                                       " set Velocity = sin(3e4*x + 1e4*y); cos(2e4*x*y + 3e4*z); "
                                       "sin(5e4*z*x)\nend\n");
    perideal_tests::RunParameters &run = bar.run;
    stable              = bar.problem->stable_time_step(bar.quiet);
    run.time_step       = fraction * stable;
    run.end_time        = 3000 * run.time_step;
    run.output_interval = 100 * run.time_step;
    return perideal_tests::run_time_loop(*bar.problem, run, bar.quiet);
  }

  /** The bar of @p base with the loads of @p loads, 2000 steps at half
   * the stable step from rest: kinetic plus strain energy equal the
   * external work to 1e-6 of it. */
  void
  check_energy_equals_work(const std::string &name,
                           const std::string &loads,
                           const std::string &claim)
  {
    Bar          bar(loads);
    auto        &problem = *bar.problem;
    const double dt      = 0.5 * problem.stable_time_step(bar.quiet);
    problem.initialize(dt);
    for (unsigned int step = 1; step <= 2000; ++step)
      problem.advance((step - 1) * dt, dt);
    const double energy = problem.kinetic_energy(dt) + problem.strain_energy();
    const double work   = problem.external_work();
    std::cout << name << ": energy " << energy << " J, external work " << work
              << " J, relative difference " << (energy - work) / work
              << std::endl;
    check(work > 0 && std::abs(energy - work) < 1e-6 * work,
          name + ": " + claim);
  }
} // namespace



int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  check(energy_drift("linear elastic") < 1e-3,
        "energy: linear, 20000 steps within 0.1%");
  check(energy_drift("St Venant-Kirchhoff") < 1e-3,
        "energy: St Venant-Kirchhoff, 20000 steps within 0.1%");

  // Constant loads of 1 MPa, and loads ramped from zero (t / 3.1e-5 MPa): the
  // work is the trapezoid 1/2 (f^n + f^{n+1}) . (u^{n+1} - u^n); the loads
  // of the steps' starts alone fail the ramp.
  for (const std::string ramp : {"", "t / 3.1e-5 * "})
    check_energy_equals_work(ramp.empty() ? "tractions" : "ramped tractions",
                             "subsection Finite elements\n"
                             " subsection Traction 1\n set Boundary id = 1\n"
                             "  set Function = " +
                               ramp +
                               "1e6; 0; 0\n end\n"
                               " subsection Traction 2\n"
                               "  set Region = plane 0,0,0, 1,0,0\n"
                               "  set Function = -" +
                               ramp + "1e6; 0; 0\n end\nend\n",
                             "energy equals the work of the tractions");
  // A body force that grows and stretches the bar (no net force).
  check_energy_equals_work(
    "ramped body force",
    "subsection Body force\n"
    " set Acceleration = t / 3.1e-5 * 1e6 * (x - 0.03) / 0.03; 0; 0\nend\n",
    "energy equals its work");

  double     stable = 0;
  const auto above  = run_at(1.1, stable);
  std::cout << "stable step " << stable
            << " s; at 110%: " << (above.stable ? "ran " : "stopped after ")
            << above.n_steps << " steps: " << above.message << std::endl;
  check(!above.stable && above.message.find("unstable") != std::string::npos &&
          above.message.find("time step") != std::string::npos,
        "110% of the stable step: detected with a message");
  const auto below = run_at(0.9, stable);
  std::cout << "at 90%: " << (below.stable ? "ran " : "stopped after ")
            << below.n_steps << " steps " << below.message << std::endl;
  check(below.stable && below.n_steps == 3000,
        "90% of the stable step: 3000 steps stable");
  // The estimate errs on the safe side by at most the Lanczos residual
  // (0.1% of omega_max^2): stable at 100% of it, unstable at 101%.
  const auto at = run_at(1.0, stable);
  std::cout << "at 100%: " << (at.stable ? "ran " : "stopped after ")
            << at.n_steps << " steps " << at.message << std::endl;
  check(at.stable && at.n_steps == 3000,
        "100% of the stable step: 3000 steps stable");
  const auto just_above = run_at(1.01, stable);
  std::cout << "at 101%: " << (just_above.stable ? "ran " : "stopped after ")
            << just_above.n_steps << " steps: " << just_above.message
            << std::endl;
  check(!just_above.stable &&
          just_above.message.find("unstable") != std::string::npos,
        "101% of the stable step: detected");
  return 0;
}
