// The coupled bar (prm/coupled_velocity_gradient_bar.prm) with finite
// elements of degree 2 and 3 and hanging nodes at the overlap (Coupling/FE
// refinements). From Q2 on, shape values and hanging-node coefficients are
// negative in places, and the lumped masses of the overlap came out
// negative or zero: the set-up refused these scenes.
// 1. Mass: the lumped masses of both regions (PD nodes with weight alpha,
//    finite elements with 1 - alpha, the slaved nodes' masses on the dofs
//    of their cells) hold the body's mass rho V to 1e-6, for Q1, Q2 and
//    Q3 with refined overlaps; every free mass is positive (the set-up
//    checks it). Not exactly: the PD nodes integrate alpha and the
//    finite elements' quadrature 1 - alpha, and the two rules differ by
//    their quadrature errors of the blend (3.2e-7 of the mass for Q1 here).
//    Slaved masses that reached their dofs short by a tenth miss by 6e-3.
// 2. Dynamics: Q2 with two refinements at the overlap meets the all-PD
//    bar's criterion over 0 - 8 us: the RMS difference of u_x and v_x at
//    the three gauges from the 1D series within 3% of the maximum.

#include <perideal/app/simulation.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <cmath>
#include <iomanip>
#include <iostream>

using namespace dealii;
using namespace perideal;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  const std::string file =
    std::string(SOURCE_DIR) + "/../prm/coupled_velocity_gradient_bar.prm";
  const double rho = 2710, l = 0.254, a = 15.396e-3;

  for (const auto &[degree, refinements] :
       std::vector<std::pair<std::string, std::string>>{{"1", "2"},
                                                        {"2", "2"},
                                                        {"3", "1"}})
    {
      ParameterHandler prm;
      App::declare_all_parameters(prm);
      App::read_parameter_file(prm, file);
      perideal_tests::set_parameter(prm,
                                    "Finite elements/Polynomial degree",
                                    degree);
      perideal_tests::set_parameter(prm,
                                    "Coupling/FE refinements",
                                    refinements);
      std::ostringstream sink;
      TimerOutput     timer(sink, TimerOutput::never, TimerOutput::wall_times);
      App::Simulation sim(prm, timer);
      auto           &integrator = sim.get_integrator();
      integrator.initialize(5e-8);
      double mass = 0;
      for (auto *region : integrator.get_regions())
        mass += integrator.total_mass(*region);
      const double exact = rho * l * a * a;
      std::cout << std::setprecision(15) << "Q" << degree << ", " << refinements
                << " refinements: mass " << mass << " kg, rho V = " << exact
                << " kg" << std::endl;
      perideal_tests::check(std::abs(mass - exact) <= 1e-6 * exact,
                            "Q" + degree + " with " + refinements +
                              " refinements at the overlap: the lumped "
                              "masses hold rho V");
    }

  const int code =
    perideal_tests::run_scene_quietly(file,
                                      {{"Output/Directory", "bar"},
                                       {"Finite elements/Polynomial degree",
                                        "2"},
                                       {"Coupling/FE refinements", "2"}});
  perideal_tests::check(code == 0, "Q2 with two refinements: run completes");
  const double c    = std::sqrt(69e9 / rho);
  const auto   rows = perideal_tests::read_csv("bar/probes.csv");
  for (unsigned int p = 0; p < 3; ++p)
    {
      const auto e = perideal_tests::bar_probe_errors(rows, p, c, l);
      std::cout << "probe " << p << ": RMS errors u " << e.rms_u << ", v "
                << e.rms_v << std::endl;
      perideal_tests::check(e.n == 161 && e.rms_u <= 0.03 && e.rms_v <= 0.03,
                            "Q2: probe " + std::to_string(p) +
                              ": RMS error of u_x and v_x within 3%");
    }
}
