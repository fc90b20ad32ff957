// Energy balance of the peridynamic side: the velocity-gradient bar
// (prm/velocity_gradient_bar.prm) with the elastic model, 1000 steps
// (50 us, a half period of the fundamental mode), fixed end. The modified
// central difference with a conservative force conserves
// kinetic (m v^{n-1/2} . v^{n+1/2} / 2) + strain (stress work + energy of
// the zero-energy-mode control) - external work up to the error of the
// hypoelastic stress integration, which is of second order in the strain
// (1e-3 here): the total must stay within 1e-6 of its initial value, while
// energy moves between its kinetic and strain parts.
//
// The work of a prescribed motion: the same bar at rest, its end x = 0
// pulled at 1 m/s (a velocity condition), 1000 steps. All the energy comes
// from the end: kinetic plus strain energy minus the external work (the
// reaction impulses times the end's mean velocity) must keep its initial
// value (the end nodes' kinetic energy) to 1e-6 of the work. Counting the
// impulse times the velocity after it alone stopped this run at step 2.
//
// The work of a body force at a held end: the same bar at rest, its end
// x = 0 held (velocity 0), loaded along its axis by a body force that
// grows, b = -1e9 t m/s^2 in x. The load's work is the trapezoid of its
// values at the step's two ends over the displacement the step makes,
// none at the held end: balance to 1e-6 of the work. The work of b^n
// alone, or over the free velocity before the end is held, misses the
// reaction's share.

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

  const int pulled_code = perideal_tests::run_scene_quietly(
    file,
    {{"Material/Model", "elastic"},
     {"Simulation/End time", "5e-5"},
     {"Initial conditions/Velocity", "0; 0; 0"},
     {"Boundary condition 1/Type", "velocity"},
     {"Boundary condition 1/Function", "-1; 0; 0"},
     {"Output/Directory", "energy_pulled"},
     {"Output/Interval", "1e-6"}});
  const auto pulled = perideal_tests::read_csv("energy_pulled/statistics.csv");
  const double work = pulled.back().at("external_work");
  const double total0    = pulled.front().at("total_energy");
  double       imbalance = 0;
  for (const auto &r : pulled)
    imbalance =
      std::max(imbalance, std::abs(r.at("total_energy") - total0) / work);
  std::cout << "pulled end: external work " << work
            << " J; largest change of kinetic + strain - work, over the work, "
            << imbalance << std::endl;
  perideal_tests::check(pulled_code == 0 && pulled.size() == 51 && work > 0,
                        "pulled end: the run completes, the end does work");
  perideal_tests::check(imbalance < 1e-6,
                        "pulled end: kinetic + strain energy - work conserved",
                        std::to_string(imbalance));

  const int held_code = perideal_tests::run_scene_quietly(
    file,
    {{"Material/Model", "elastic"},
     {"Simulation/End time", "5e-5"},
     {"Initial conditions/Velocity", "0; 0; 0"},
     {"Boundary condition 1/Type", "velocity"},
     {"Boundary condition 1/Function", "0; 0; 0"},
     {"Body force/Acceleration", "-1e9*t; 0; 0"},
     {"Output/Directory", "energy_body_force"},
     {"Output/Interval", "1e-6"}});
  const auto held =
    perideal_tests::read_csv("energy_body_force/statistics.csv");
  const double held_work      = held.back().at("external_work");
  double       held_imbalance = 0;
  for (const auto &r : held)
    held_imbalance = std::max(held_imbalance,
                              std::abs(r.at("total_energy") -
                                       held.front().at("total_energy")) /
                                held_work);
  std::cout << "body force, held end: external work " << held_work
            << " J; largest change of kinetic + strain - work, over the work, "
            << held_imbalance << std::endl;
  perideal_tests::check(held_code == 0 && held.size() == 51 && held_work > 0,
                        "body force, held end: the run completes, the load "
                        "does work");
  perideal_tests::check(held_imbalance < 1e-6,
                        "body force, held end: kinetic + strain energy - work "
                        "conserved",
                        std::to_string(held_imbalance));
}
