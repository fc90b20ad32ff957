// Energy balance of the peridynamic side: the velocity-gradient bar
// (prm/velocity_gradient_bar.prm) with the elastic model, 1000 steps
// (50 us, a half period of the fundamental mode), fixed end. The modified
// central difference with a conservative force conserves
// kinetic (m v^{n-1/2} . v^{n+1/2} / 2) + strain (stress work + energy of
// the zero-energy-mode control) - external work up to the error of the
// hypoelastic stress integration, which is of second order in the strain
// (1e-3 here): the total must stay within 1e-6 of its initial value, while
// energy moves between its kinetic and strain parts.

#include <perideal/app/application.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

using namespace dealii;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  const std::string file =
    std::string(SOURCE_DIR) + "/../prm/velocity_gradient_bar.prm";
  const int code =
    perideal_tests::run_scene_quietly(file,
                                      {{"Material/Model", "elastic"},
                                       {"Simulation/End time", "5e-5"},
                                       {"Output/Directory", "energy"},
                                       {"Output/Interval", "1e-6"}});

  const auto   rows  = perideal_tests::read_csv("energy/statistics.csv");
  const double e0    = rows.front().at("total_energy");
  double       drift = 0, max_strain = 0;
  for (const auto &r : rows)
    {
      drift      = std::max(drift, std::abs(r.at("total_energy") - e0) / e0);
      max_strain = std::max(max_strain, r.at("strain_energy") / e0);
    }
  std::cout << rows.size()
            << " rows; largest relative change of the total energy " << drift
            << "; largest strain energy / total " << max_strain << std::endl;
  perideal_tests::check(code == 0 && rows.size() == 51,
                        "run completes with 51 rows");
  perideal_tests::check(max_strain > 0.5, "energy moves into strain energy");
  perideal_tests::check(drift < 1e-6,
                        "total energy conserved to 1e-6",
                        std::to_string(drift));
}
