// One and two threads give the same run to the bit: the default scene
// (the coupled notched bar, Q1 cell loop) over 0 - 10 us, cracks running
// at the notch, and the Q2 velocity-gradient bar over 0 - 8 us with both
// FE kernels (the cell loop's shared stiffness matrices, what auto
// chooses, and the matrix-free kernel). The PD node loops write each
// node's own entries and add its family in a fixed order; both FE kernels
// add two fixed halves of the cells (the cell loop's point kernel, where
// it runs alone, adds the cells in cell order); and the FEValues of the
// set-up (the lumped
// mass, the cell loop's gradients) run on one thread, because deal.II's
// differ in the last bits with the thread count. So the probes must be the
// same, and the broken-bond counts at every output.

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
      const std::string &kernel,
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
    if (!kernel.empty())
      perideal_tests::set_parameter(prm,
                                    "Finite elements/Internal force kernel",
                                    kernel);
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
  struct Case
  {
    std::string  scene, kernel;
    unsigned int n_steps;
  };
  for (const Case &c : {Case{"coupled_notched_bar", "", 200},
                        Case{"fem_velocity_gradient_bar", "", 160},
                        Case{"fem_velocity_gradient_bar", "matrix-free", 160}})
    {
      const std::string name =
        c.scene + (c.kernel.empty() ? "" : " (" + c.kernel + ")");
      const std::string stem =
        c.scene + (c.kernel.empty() ? "" : "_" + c.kernel);
      run(c.scene, c.kernel, c.n_steps, 1, stem + "_one_thread");
      run(c.scene, c.kernel, c.n_steps, 2, stem + "_two_threads");
      const double worst =
        perideal_tests::probe_difference(stem + "_one_thread/probes.csv",
                                         stem + "_two_threads/probes.csv");
      std::cout << name << ": largest probe difference " << worst
                << " of the quantity's scale" << std::endl;
      perideal_tests::check(worst == 0,
                            name + ": the same probes on 1 and 2 threads");
    }
  const auto one =
    perideal_tests::read_csv("coupled_notched_bar_one_thread/statistics.csv");
  const auto two =
    perideal_tests::read_csv("coupled_notched_bar_two_threads/statistics.csv");
  bool bonds = !one.empty() && one.size() == two.size() &&
               one.back().at("broken_bonds") > 0;
  for (unsigned int k = 0; bonds && k < one.size(); ++k)
    bonds = one[k].at("broken_bonds") == two[k].at("broken_bonds");
  perideal_tests::check(bonds,
                        "bonds broke, the same at every output on 1 and 2 "
                        "threads");
}
