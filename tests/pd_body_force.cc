// A free body under a uniform body force per unit mass g (the
// "Body force" subsection): it translates rigidly, so the internal force
// and the stress stay zero, and the modified central difference gives
// exactly u^n = g dt^2 n (n + 1) / 2 at every node (sum of v^k = k g dt).
// The work of a constant force is the force times the displacement: the
// external work must be M g . u^n (M the body's mass, rho times the box's
// volume), and the scheme's kinetic energy 1/2 M v^{n-1/2} v^{n+1/2}
// equals it (no strain energy in a translation).
//
// Then a body force that grows, b = c t: v^{k+1/2} = c dt^2 k (k + 1) / 2
// and u^n = c dt^3 (n - 1) n (n + 1) / 6 if each kick uses b(t_k). The
// work of the trapezoid, sum M (b_k + b_{k+1}) / 2 . (u^{k+1} - u^k), equals
// the scheme's kinetic energy M v^{n-1/2} v^{n+1/2} / 2 =
// M c^2 dt^4 (n - 1) n^2 (n + 1) / 8 exactly; the work of b_k alone falls
// short by about 1/n, and a kinetic energy formed with b(t_{n-1}) too.


#include <deal.II/base/mpi.h>

#include "tests.h"

using namespace dealii;
using namespace perideal;

namespace
{
  /** The free box of both cases (6 x 4 x 4 mm, 6 x 4 x 4 nodes, rho =
   * 2710 kg/m^3) under the body force per unit mass @p acceleration. */
  std::string
  free_box(const std::string &acceleration)
  {
    return R"(
      subsection Geometry
        set Box lower corner = 0, 0, 0
        set Box upper corner = 0.006, 0.004, 0.004
        set Subdivisions = 6, 4, 4
      end
      subsection Material
        set Density = 2710
      end
      subsection Body force
        set Acceleration = )" +
           acceleration + R"(
      end
      subsection Output
        set Directory = out
        set Field formats = none
      end)";
  }

  void
  ramped_body_force()
  {
    const double     c = -4.905e9; // m/s^3
    ParameterHandler prm;
    perideal_tests::parse_from_string(prm, free_box("0; 0; -4.905e9*t"));
    perideal_tests::QuietProblem quiet_problem(prm);
    perideal_tests::PDProblem   &problem = *quiet_problem.problem;
    const double                 dt      = 1e-7;
    problem.initialize(dt);
    const double n = 200;
    for (unsigned int k = 0; k < n; ++k)
      problem.advance(k * dt, dt);
    const auto  &model = problem.get_model();
    const double u_n   = c * std::pow(dt, 3) * (n - 1) * n * (n + 1) / 6.;
    double       err   = 0;
    for (unsigned int i = 0; i < model.get_nodes().n_owned; ++i)
      err =
        std::max(err,
                 (model.displacement[i] - Tensor<1, 3>({0., 0., u_n})).norm() /
                   std::abs(u_n));
    const double mass = 2710 * 0.006 * 0.004 * 0.004;
    const double exact =
      mass * c * c * std::pow(dt, 4) * (n - 1) * n * n * (n + 1) / 8.;
    const double work    = problem.external_work();
    const double kinetic = problem.kinetic_energy(dt);
    std::cout << "b = c t: displacement error " << err
              << "; M v^{n-1/2} v^{n+1/2} / 2 = " << exact
              << " J; external work and kinetic energy off by "
              << (work - exact) / exact << ", " << (kinetic - exact) / exact
              << std::endl;
    perideal_tests::check(err < 1e-12,
                          "b = c t: u = c dt^3 (n-1) n (n+1) / 6 everywhere");
    perideal_tests::check(std::abs(work - exact) < 1e-12 * exact,
                          "b = c t: external work by the trapezoid",
                          std::to_string((work - exact) / exact));
    perideal_tests::check(std::abs(kinetic - exact) < 1e-12 * exact,
                          "b = c t: kinetic energy with b(t_n)",
                          std::to_string((kinetic - exact) / exact));
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  ParameterHandler prm;
  perideal_tests::parse_from_string(prm, free_box("0; 0; -9.81e4"));
  perideal_tests::QuietProblem quiet_problem(prm);
  perideal_tests::PDProblem   &problem = *quiet_problem.problem;
  const double                 dt      = 1e-7;
  problem.initialize(dt);
  const unsigned int n = 200;
  for (unsigned int k = 0; k < n; ++k)
    problem.advance(k * dt, dt);
  const auto  &model    = problem.get_model();
  const double expected = -9.81e4 * dt * dt * n * (n + 1) / 2.;
  double       err = 0, stress = 0;
  for (unsigned int i = 0; i < model.get_nodes().n_owned; ++i)
    {
      err = std::max(
        err,
        (model.displacement[i] - Tensor<1, 3>({0., 0., expected})).norm() /
          std::abs(expected));
      stress = std::max(stress, model.cauchy_stress[i].norm());
    }
  std::cout << "displacement error " << err << ", max |sigma| " << stress
            << " Pa" << std::endl;
  perideal_tests::check(err < 1e-12, "u = g dt^2 n (n+1)/2 at every node");
  // Relative to the stress of a 1e-3 strain state, as in pd_rigid_motion.
  perideal_tests::check(stress < 1e-10 * 200e9 * 1e-3,
                        "no stress in rigid translation");

  const double mass    = 2710 * 0.006 * 0.004 * 0.004;
  const double work    = problem.external_work();
  const double kinetic = problem.kinetic_energy(dt);
  const double exact   = mass * -9.81e4 * expected;
  std::cout << "M g u " << exact << " J; external work and kinetic energy "
            << "off by " << (work - exact) / exact << ", "
            << (kinetic - exact) / exact << std::endl;
  perideal_tests::check(std::abs(work - exact) < 1e-12 * exact,
                        "external work = M g . u");
  perideal_tests::check(std::abs(kinetic - exact) < 1e-12 * exact,
                        "kinetic energy = external work");

  ramped_body_force();
}
