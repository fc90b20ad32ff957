// The velocity-gradient bar of Warren et al. (2009), section 4.2, with
// finite elements only, against the 1D wave solution of the paper
// (c = sqrt(E / rho), l = 0.254 m, u(0, t) = 0, u_x(l, t) = 0,
// v(x, 0) = 100 x / l):
//   u(x, t) = sum_n 1600 l sin((2n-1) pi/2) / (c ((2n-1) pi)^3)
//             sin(c (2n-1) pi t / (2 l)) sin((2n-1) pi x / (2 l)),
// v its time derivative, summed here to 4000 terms (the terms fall as
// n^-3 for u, n^-2 for v). Acceptance (issue 5): the RMS difference over
// 0 - 8 us of u_x and v_x at x = 0.051, 0.127, 0.254 m is at most 3% of
// the quantity's maximum magnitude for prm/fem_velocity_gradient_bar.prm
// and at most 1% on the finest mesh of a refinement study (Q1, three
// meshes halving h); the errors and observed orders go to the screen.
// The 3D bar has a free lateral surface, so the 1D solution is matched up
// to lateral inertia effects of order (nu k a)^2, which are small here.
#include "fem_bar_common.h"
#include "tests.h"

#include <algorithm>

using namespace perideal_tests;

namespace
{
  const double E = 69e9, rho = 2710, l = 0.254;

  double
  series(const double x, const double t, const bool velocity)
  {
    const double c = std::sqrt(E / rho);
    double       s = 0;
    for (unsigned int n = 1; n <= 4000; ++n)
      {
        const double k = (2. * n - 1) * M_PI;
        const double a = 1600 * l * std::sin(k / 2) / (c * k * k * k);
        const double w = c * k / (2 * l);
        s += a * (velocity ? w * std::cos(w * t) : std::sin(w * t)) *
             std::sin(k * x / (2 * l));
      }
    return s;
  }

  /** The largest RMS error relative to the maximum magnitude over the
   * probes and u_x, v_x; prints each. */
  double
  bar_error(const History &history, const double dt, const std::string &name)
  {
    double worst = 0;
    for (unsigned int p = 0; p < history[0].size(); ++p)
      for (const bool velocity : {false, true})
        {
          const double x   = history[0][p].position[0];
          double       sum = 0, peak = 0;
          for (unsigned int n = 0; n < history.size(); ++n)
            {
              const double exact = series(x, n * dt, velocity);
              const double fe    = velocity ? history[n][p].velocity[0] :
                                              history[n][p].displacement[0];
              sum += (fe - exact) * (fe - exact);
              peak = std::max(peak, std::abs(exact));
            }
          const double e = std::sqrt(sum / history.size()) / peak;
          std::cout << name << ": x = " << x << (velocity ? " v_x" : " u_x")
                    << " RMS error " << 100 * e << "% of max" << std::endl;
          worst = std::max(worst, e);
        }
    return worst;
  }
} // namespace



int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();
  const std::string prm_file =
    std::filesystem::path(__FILE__).parent_path().parent_path() /
    "prm/fem_velocity_gradient_bar.prm";
  const std::string quiet = "subsection Output\n set Directory = bar_output\n"
                            " set Field formats = none\nend\n";

  {
    dealii::ParameterHandler prm;
    read_parameters(prm, quiet, prm_file);
    const History history = run_problem(prm, MPI_COMM_WORLD);
    const double  e = bar_error(history, 5e-8, "prm/fem_velocity_gradient_bar");
    check(e <= 0.03, "input file: RMS error of u_x, v_x within 3%");
  }

  // Over 0 - 8 us the gauges at 0.051 and 0.127 m lie where the exact
  // field is affine (u = 100 x t / l whatever c). Over a period of the
  // fundamental mode (4 l / c = 201 us) the reflections from the free end
  // sweep every gauge, and the wave speed sets the phase: a modulus or a
  // mass 10% off moves c by about 5%. Q2, 50 x 2 x 2 cells: 2.1% at worst
  // in doc/studies/bar_fem.md (0 - 200 us, the automatic step).
  {
    dealii::ParameterHandler prm;
    read_parameters(prm,
                    quiet +
                      "subsection Simulation\n set End time = 2e-4\nend\n"
                      "subsection Geometry\n set Subdivisions = 50, 2, 2\n"
                      "end\n",
                    prm_file);
    const History history = run_problem(prm, MPI_COMM_WORLD);
    const double  e       = bar_error(history, 5e-8, "0 - 200 us, Q2 50 cells");
    check(e <= 0.03, "0 - 200 us: RMS error of u_x, v_x within 3%");
  }

  // Refinement study: Q1, h = 10.16, 5.08, 2.54 mm along the bar.
  std::vector<double> errors;
  for (const unsigned int n : {25u, 50u, 100u})
    {
      dealii::ParameterHandler prm;
      const unsigned int       m = n / 25;
      read_parameters(prm,
                      quiet +
                        "subsection Finite elements\n"
                        " set Polynomial degree = 1\nend\n"
                        "subsection Geometry\n set Subdivisions = " +
                        std::to_string(n) + ", " + std::to_string(m) + ", " +
                        std::to_string(m) + "\nend\n",
                      prm_file);
      const History history = run_problem(prm, MPI_COMM_WORLD);
      errors.push_back(
        bar_error(history, 5e-8, "Q1 mesh " + std::to_string(n) + " cells"));
    }
  // The same study for the exactly one-dimensional variant of the problem
  // (nu = 0, v = 100 x / l as in the series' initial condition): no
  // lateral inertia and no data mismatch (394 vs 100 / 0.254 = 393.7 1/s,
  // 0.076% of v), so the error is the discretisation error alone.
  std::vector<double> errors_1d;
  for (const unsigned int n : {25u, 50u, 100u})
    {
      dealii::ParameterHandler prm;
      const unsigned int       m = n / 25;
      read_parameters(prm,
                      quiet +
                        "subsection Finite elements\n"
                        " set Polynomial degree = 1\nend\n"
                        "subsection Material\n"
                        " set Poisson's ratio = 0\nend\n"
                        "subsection Initial conditions\n"
                        " set Velocity = 100*x/0.254; 0; 0\nend\n"
                        "subsection Geometry\n set Subdivisions = " +
                        std::to_string(n) + ", " + std::to_string(m) + ", " +
                        std::to_string(m) + "\nend\n",
                      prm_file);
      const History history = run_problem(prm, MPI_COMM_WORLD);
      errors_1d.push_back(
        bar_error(history, 5e-8, "1D variant, Q1 " + std::to_string(n)));
    }
  for (const auto *e : {&errors, &errors_1d})
    for (unsigned int k = 0; k < e->size(); ++k)
      std::cout << (e == &errors ? "refinement study (paper data)" :
                                   "refinement study (1D variant)")
                << ": h = " << 0.254 / (25 << k) * 1e3
                << " mm, worst RMS error " << 100 * (*e)[k] << "%"
                << (k > 0 ? ", observed order " +
                              std::to_string(std::log2((*e)[k - 1] / (*e)[k])) :
                            std::string())
                << std::endl;
  check(errors.back() <= 0.01, "finest mesh: RMS error within 1%");
  check(errors[2] < errors[1] && errors[1] < errors[0],
        "error decreases with h");
  check(errors_1d[2] < errors_1d[1] && errors_1d[1] < errors_1d[0],
        "1D variant: error decreases with h");
  return 0;
}
