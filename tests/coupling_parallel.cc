// The coupled scenes on two MPI processes against one (issue 10): the
// coupled bar over 0 - 8 us and the coupled notched bar to 10 us (cracks
// running). The slaved nodes live on the owner of their finite element
// cell, so the partitions differ in more than the PD blocks; sums over
// processes and over a finite element dof's cells come in another order,
// so probes.csv must agree to 1e-10 of each quantity's largest magnitude
// (displacement, velocity, stress, strain: a component that is zero by
// symmetry carries only round-off and has no scale of its own), and the
// broken-bond counts in statistics.csv exactly.

#include <perideal/app/simulation.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <cmath>
#include <filesystem>
#include <iostream>

using namespace dealii;
using namespace perideal;

namespace
{
  void
  run(const MPI_Comm     comm,
      const std::string &scene,
      const std::string &directory,
      const unsigned int n_steps)
  {
    ParameterHandler prm;
    App::declare_all_parameters(prm);
    App::read_parameter_file(prm, std::string(SOURCE_DIR) + "/../prm/" + scene);
    perideal_tests::set_parameter(prm, "Output/Directory", directory);
    perideal_tests::set_parameter(prm, "Output/Field formats", "none");
    IO::OutputParameters output;
    output.parse_parameters(prm);
    if (Utilities::MPI::this_mpi_process(comm) == 0)
      std::filesystem::create_directories(directory);
    std::ostringstream sink;
    TimerOutput        timer(sink, TimerOutput::never, TimerOutput::wall_times);
    App::Simulation    sim(prm, timer, comm);
    sim.open_output(output);
    const double dt = 5e-8;
    sim.get_integrator().initialize(dt);
    sim.write_output(0, 0, dt, 0, false);
    for (unsigned int n = 1; n <= n_steps; ++n)
      {
        sim.get_integrator().advance((n - 1) * dt, dt);
        if (n % 5 == 0)
          sim.write_output(n, n * dt, dt, 0, false);
      }
  }

  void
  compare(const std::string &name)
  {
    const double worst =
      perideal_tests::probe_difference(name + "_one/probes.csv",
                                       name + "_two/probes.csv");
    const bool same = std::isfinite(worst);
    std::cout << name << ": largest probe difference " << worst
              << " of the quantity's scale" << std::endl;
    perideal_tests::check(same && worst <= 1e-10,
                          name +
                            ": probes agree to 1e-10 on 1 and 2 processes");
    const auto s1    = perideal_tests::read_csv(name + "_one/statistics.csv");
    const auto s2    = perideal_tests::read_csv(name + "_two/statistics.csv");
    bool       bonds = !s1.empty() && s1.size() == s2.size();
    for (unsigned int k = 0; bonds && k < s1.size(); ++k)
      bonds = s1[k].at("broken_bonds") == s2[k].at("broken_bonds");
    perideal_tests::check(bonds,
                          name +
                            ": broken bonds identical on 1 and 2 processes");
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  const std::vector<std::pair<std::string, std::string>> scenes = {
    {"coupled_velocity_gradient_bar.prm", "bar"},
    {"coupled_notched_bar.prm", "notched"}};
  const std::vector<unsigned int> steps = {160, 200};
  if (root)
    {
      perideal_tests::initlog();
      for (unsigned int s = 0; s < scenes.size(); ++s)
        run(MPI_COMM_SELF,
            scenes[s].first,
            scenes[s].second + "_one",
            steps[s]);
    }
  for (unsigned int s = 0; s < scenes.size(); ++s)
    run(MPI_COMM_WORLD, scenes[s].first, scenes[s].second + "_two", steps[s]);
  if (!root)
    return 0;
  perideal_tests::check(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) == 2,
                        "two processes");
  for (const auto &scene : scenes)
    compare(scene.second);
  const auto s = perideal_tests::read_csv("notched_two/statistics.csv");
  perideal_tests::check(s.back().at("broken_bonds") > 100,
                        "bonds broke in the notched bar by 10 us");
}
