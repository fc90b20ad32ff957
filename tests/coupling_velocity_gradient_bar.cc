// The coupled bar, prm/coupled_velocity_gradient_bar.prm: peridynamics in
// the middle third, Q1 finite elements elsewhere (issue 10).
// 1. Over 0 - 8 us, the RMS difference of u_x and v_x at x = 0.051 (finite
//    elements), 0.127 (peridynamics) and 0.254 m (finite elements, free
//    end) from the 1D series solution of a bar fixed at 0 and free at
//    l = 0.254 m with v = 100 x / l is at most 3% of the quantity's
//    maximum, the criterion of the all-PD bar.
// 2. Energy: the coupling is variational (the slaved nodes' motion is N u,
//    their forces go back through N^T, masses alike), so with the central
//    difference the total energy kinetic + strain - work is conserved up to
//    the scheme's bounded oscillation: over 20,000 steps of free vibration
//    it must stay within 0.1% of its initial value, with no drift.

#include <perideal/app/simulation.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <cmath>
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
  const int code =
    perideal_tests::run_scene_quietly(file, {{"Output/Directory", "bar"}});
  perideal_tests::check(code == 0, "run completes");

  const double E = 69e9, rho = 2710, c = std::sqrt(E / rho), l = 0.254;
  const auto   rows = perideal_tests::read_csv("bar/probes.csv");
  for (unsigned int p = 0; p < 3; ++p)
    {
      const auto e = perideal_tests::bar_probe_errors(rows, p, c, l);
      perideal_tests::check(e.n == 161 && e.rms_u <= 0.03 && e.rms_v <= 0.03,
                            "probe " + std::to_string(p) +
                              ": RMS error of u_x and v_x within 3%");
    }

  // Free vibration for 20,000 steps (nothing is prescribed after the
  // start but the fixed end, which does no work).
  ParameterHandler prm;
  App::declare_all_parameters(prm);
  App::read_parameter_file(prm, file);
  std::ostringstream sink;
  TimerOutput        timer(sink, TimerOutput::never, TimerOutput::wall_times);
  App::Simulation    sim(prm, timer);
  const double       dt         = 5e-8;
  auto              &integrator = sim.get_integrator();
  integrator.initialize(dt);
  auto energy = [&](const unsigned int n) {
    const IO::StatisticsRow r = sim.statistics_row(n, n * dt, dt, 0);
    return r.kinetic_energy + r.strain_energy - r.external_work;
  };
  const double e0    = energy(0);
  double       worst = 0, last = 0;
  for (unsigned int n = 1; n <= 20000; ++n)
    {
      integrator.advance((n - 1) * dt, dt);
      if (n % 500 == 0)
        {
          last  = (energy(n) - e0) / e0;
          worst = std::max(worst, std::abs(last));
        }
    }
  std::cout << "total energy over 20000 steps: largest relative change "
            << worst << ", at the end " << last << std::endl;
  perideal_tests::check(worst <= 1e-3,
                        "total energy within 0.1% over 20000 steps");
}
