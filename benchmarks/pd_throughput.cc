// Throughput of the correspondence core on the paper's 16,770-node notched
// bar lattice (prm/notched_bar.prm, delta = 3.015 x 2.566 mm): 200 steps
// with 1 and with 2 threads. Prints directed bonds per second (each i->j
// entry counts once per step), node-steps per second and peak memory per
// node, each for the two bond strains of the failure check (the endpoint
// average, and the same with the bond stretch, which no bound lets skip
// most bonds). Usage: [mpirun -np P] pd_throughput [file.prm] [steps];
// with P processes the figures are for all of them together, threads per
// process.

#include <perideal/app/application.h>
#include <perideal/pd/pd_region.h>
#include <perideal/time_integration/integrator.h>
#include <perideal/time_integration/time_loop.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>

#include <fstream>
#include <iostream>
#include <sstream>

using namespace dealii;
using namespace perideal;

namespace
{
  /** Peak resident memory of this process [bytes] (VmHWM). */
  double
  peak_memory()
  {
    std::ifstream in("/proc/self/status");
    std::string   line;
    while (std::getline(in, line))
      if (line.rfind("VmHWM:", 0) == 0)
        return std::stod(line.substr(6)) * 1024.;
    return 0;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const std::string                file =
    argc > 1 ? argv[1] :
                              std::string(PERIDEAL_SOURCE_DIR) + "/prm/notched_bar.prm";
  const unsigned int n_steps = argc > 2 ? std::stoi(argv[2]) : 200;

  for (const unsigned int n_threads : {1u, 2u})
    for (const std::string bond_strain :
         {"endpoint average", "endpoint average with bond stretch"})
      {
        MultithreadInfo::set_thread_limit(n_threads);
        ParameterHandler prm;
        App::declare_all_parameters(prm);
        App::read_parameter_file(prm, file);
        prm.enter_subsection("Damage");
        prm.set("Bond strain", bond_strain);
        prm.leave_subsection();
        prm.enter_subsection("Output");
        prm.set("Field formats", "none");
        prm.set("Directory", "benchmark_output");
        prm.leave_subsection();
        TimeIntegration::TimeLoopParameters run;
        run.parse_parameters(prm);
        std::ostringstream sink;
        TimerOutput timer(sink, TimerOutput::never, TimerOutput::wall_times);
        PD::PeridynamicRegion       region(prm, timer);
        TimeIntegration::Integrator integrator({&region});
        const double                dt = run.time_step;
        integrator.initialize(dt);

        MPI_Barrier(MPI_COMM_WORLD);
        Timer clock;
        for (unsigned int n = 0; n < n_steps; ++n)
          integrator.advance(n * dt, dt);
        MPI_Barrier(MPI_COMM_WORLD);
        const double seconds = clock.wall_time();

        // Figures for all processes together.
        const auto  &model   = region.get_model();
        const double n_nodes = model.get_nodes().n_global;
        const double n_bonds =
          Utilities::MPI::sum(double(model.get_bonds().n_bonds()),
                              MPI_COMM_WORLD);
        const double memory =
          Utilities::MPI::sum(peak_memory(), MPI_COMM_WORLD);
        const double pd_memory =
          Utilities::MPI::sum(double(model.memory_consumption()),
                              MPI_COMM_WORLD);
        const unsigned long broken = region.n_broken_bonds();
        const auto          sections =
          timer.get_summary_data(TimerOutput::total_wall_time);
        const auto failure_time = sections.find("pd: bond failure");
        if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
          continue;
        std::cout << "processes "
                  << Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD)
                  << ", threads per process " << n_threads << ": " << n_nodes
                  << " nodes, " << n_bonds << " directed bonds, " << n_steps
                  << " steps in " << seconds
                  << " s; bond strain: " << bond_strain << ", failure check "
                  << (failure_time == sections.end() ? 0. :
                                                       failure_time->second)
                  << " s\n"
                  << "  directed bonds per second  "
                  << n_bonds * n_steps / seconds / 1e6 << " million\n"
                  << "  node-steps per second      "
                  << n_nodes * n_steps / seconds / 1e6 << " million\n"
                  << "  broken bonds at the end    " << broken << "\n"
                  << "  peak memory per node       " << memory / n_nodes
                  << " bytes (all processes' peaks " << memory / 1048576.
                  << " MiB, with the deal.II mesh used in set-up and the MPI "
                     "runtime)\n"
                  << "  PD data per node           " << pd_memory / n_nodes
                  << " bytes (nodes, ghosts, bonds, kinematic and material "
                     "state; critical values add 8 bytes per bond)"
                  << std::endl;
      }
}