// Warren et al. (2009) section 4.4 through prm/pristine_bar.prm: no notch,
// L = diag(7874, -2622, -2622) 1/s. The lateral rate is -nu times the
// axial one (nu = 0.333), so the bar deforms homogeneously away from its
// ends: F = I + L t and E = (F^T F - I)/2 = diag(p, q, q), whose equivalent
// strain (2/3)(p - q) reaches the critical 0.0042 at t_h = 0.599 us
// (formula below). Checked: no bond breaks before t_h, and at least 99% of
// the bonds are broken by 1.75 us (the paper's Fig. 8).

#include <perideal/app/application.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

using namespace dealii;
using namespace perideal;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
  perideal_tests::initlog();
  const double A = 7874. + 2622., B = 0.5 * (7874. * 7874. - 2622. * 2622.);
  const double t_h = (-A + std::sqrt(A * A + 4 * B * 0.0063)) / (2 * B);

  ParameterHandler prm;
  App::declare_all_parameters(prm);
  App::read_parameter_file(prm,
                           std::string(SOURCE_DIR) +
                             "/../prm/pristine_bar.prm");
  perideal_tests::set_parameter(prm, "Output/Directory", "pristine");
  perideal_tests::set_parameter(prm, "Output/Field formats", "none");
  perideal_tests::QuietProblem         quiet_problem(prm);
  perideal_tests::PDProblem           &problem = *quiet_problem.problem;
  const perideal_tests::RunParameters &run     = quiet_problem.run;
  const double                         dt      = run.time_step;
  problem.initialize(dt);
  const double n_bonds = problem.get_model().get_bonds().n_bonds() / 2.;

  double        t_first = -1, fraction_at_175 = 0;
  unsigned long broken_before = 0;
  for (unsigned int n = 1; n * dt <= 1.75e-6 + 1e-12; ++n)
    {
      problem.advance((n - 1) * dt, dt);
      const double t      = n * dt;
      const auto   broken = problem.n_broken_bonds();
      if (t < t_h)
        broken_before = broken;
      if (t_first < 0 && broken > 0)
        t_first = t;
      fraction_at_175 = broken / n_bonds;
    }
  std::cout << "homogeneous critical time " << t_h
            << " s; first broken bond at " << t_first
            << " s; broken fraction at 1.75 us " << fraction_at_175
            << std::endl;
  perideal_tests::check(problem.get_model().get_nodes().n_owned == 16900,
                        "16,900 nodes");
  perideal_tests::check(broken_before == 0,
                        "no bond broken before the homogeneous critical time");
  perideal_tests::check(fraction_at_175 >= 0.99,
                        "at least 99% of bonds broken by 1.75 us");
}
