// One and two threads give the same run: the default scene (the coupled
// notched bar) over 0 - 10 us, cracks running at the notch. The PD node
// loops write each node's own entries and add its family in a fixed order,
// so thread count cannot change them; the finite element cells are summed
// in chunks whose order changes with the thread count, so the probes must
// agree to 1e-12 of each quantity's largest magnitude, and the broken-bond
// counts at every output exactly. The Q2 velocity-gradient bar over
// 0 - 8 us gives the same probes to the bit: its forces come from the
// matrix-free kernel in two fixed halves of the cells (concurrent on two
// threads), and its lumped mass is computed on one thread.

#include <perideal/app/simulation.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include "tests.h"

#include <cmath>
#include <filesystem>
#include <iostream>

using namespace dealii;
using namespace perideal;

namespace
{
  /** Run prm/@p scene.prm for @p n_steps steps of 5e-8 s. */
  void
  run(const std::string &scene,
      const unsigned int n_steps,
      const unsigned int n_threads,
      const std::string &directory)
  {
    MultithreadInfo::set_thread_limit(n_threads);
    ParameterHandler prm;
    App::declare_all_parameters(prm);
    App::read_parameter_file(prm,
                             std::string(SOURCE_DIR) + "/../prm/" + scene +
                               ".prm");
    perideal_tests::set_parameter(prm, "Output/Directory", directory);
    perideal_tests::set_parameter(prm, "Output/Field formats", "none");
    IO::OutputParameters output;
    output.parse_parameters(prm);
    std::filesystem::create_directories(directory);
    std::ostringstream sink;
    TimerOutput        timer(sink, TimerOutput::never, TimerOutput::wall_times);
    App::Simulation    sim(prm, timer, MPI_COMM_SELF);
    sim.open_output(output);
    const double dt = 5e-8;
    sim.get_integrator().initialize(dt);
    sim.write_output(0, 0, dt, 0, false);
    for (unsigned int n = 1; n <= n_steps; ++n)
      {
        sim.get_integrator().advance((n - 1) * dt, dt);
        if (n % 10 == 0)
          sim.write_output(n, n * dt, dt, 0, false);
      }
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  run("coupled_notched_bar", 200, 1, "one_thread");
  run("coupled_notched_bar", 200, 2, "two_threads");
  const double worst =
    perideal_tests::probe_difference("one_thread/probes.csv",
                                     "two_threads/probes.csv");
  std::cout << "largest probe difference " << worst
            << " of the quantity's scale" << std::endl;
  perideal_tests::check(worst <= 1e-12,
                        "probes agree to 1e-12 on 1 and 2 threads");
  const auto one   = perideal_tests::read_csv("one_thread/statistics.csv");
  const auto two   = perideal_tests::read_csv("two_threads/statistics.csv");
  bool       bonds = !one.empty() && one.size() == two.size() &&
               one.back().at("broken_bonds") > 0;
  for (unsigned int k = 0; bonds && k < one.size(); ++k)
    bonds = one[k].at("broken_bonds") == two[k].at("broken_bonds");
  perideal_tests::check(bonds,
                        "bonds broke, the same at every output on 1 and 2 "
                        "threads");

  run("fem_velocity_gradient_bar", 160, 1, "fe_one_thread");
  run("fem_velocity_gradient_bar", 160, 2, "fe_two_threads");
  const double fe_worst =
    perideal_tests::probe_difference("fe_one_thread/probes.csv",
                                     "fe_two_threads/probes.csv");
  std::cout << "Q2 bar: largest probe difference " << fe_worst
            << " of the quantity's scale" << std::endl;
  perideal_tests::check(fe_worst == 0,
                        "Q2 matrix-free bar: the same probes on 1 and 2 "
                        "threads");
}
