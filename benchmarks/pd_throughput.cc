// Throughput, set-up time and memory of the correspondence core, one
// configuration per run (peak memory is a process's lifetime maximum, so
// each configuration needs a process of its own; benchmarks/pd_scaling.sh
// runs the set and prints the parallel efficiencies).
//
// Usage: [mpirun -np P] pd_throughput [options]
//   --prm FILE          scene (default prm/notched_bar.prm, 16,770 nodes)
//   --refine K          K times the scene's Geometry/Subdivisions in every
//                       direction, same horizon factor (K = 4: 1.07 M nodes)
//   --steps N           time steps timed (default 200)
//   --threads T         threads per process (default 1)
//   --bond-strain S     'average' or 'stretch' (the failure check with the
//                       bond's own stretch; default: the scene's)
//   --energy-check C    'on': every step evaluates the energy balance by
//                       the energy check's route, as the time loop does
//                       between output steps: exact every
//                       EnergyCheck::exact_interval steps, the estimate
//                       between (default 'off')
//
// Prints directed bonds per second (each i->j entry counts once per step),
// node-steps per second, the set-up time (nodes, families, ghosts, shape
// tensors), the seconds per section, and the peak resident memory of all
// processes together per node and per directed bond, and the same with the
// shared library pages counted once (physical memory). Scratch output goes to
// a temporary directory that is removed at the end.

#include <perideal/app/application.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/pd/pd_region.h>
#include <perideal/time_integration/integrator.h>
#include <perideal/time_integration/time_loop.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>

#include "proc_status.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

using namespace dealii;
using namespace perideal;

namespace
{
  using benchmarks::status_bytes;

  /** Peak resident memory of this process [bytes] (VmHWM). */
  double
  peak_memory()
  {
    return status_bytes("VmHWM:");
  }

  /**
   * Resident pages of mapped files [bytes] (RssFile): mostly the shared
   * libraries' code, which every process of a node maps from one copy in
   * the page cache.
   */
  double
  file_memory()
  {
    return status_bytes("RssFile:");
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  const bool root = Utilities::MPI::this_mpi_process(comm) == 0;

  std::string  file = std::string(PERIDEAL_SOURCE_DIR) + "/prm/notched_bar.prm";
  unsigned int refine = 1, n_steps = 200, n_threads = 1;
  std::string  bond_strain;
  bool         energy_check = false;
  for (int a = 1; a + 1 < argc; a += 2)
    {
      const std::string key = argv[a], value = argv[a + 1];
      if (key == "--prm")
        file = value;
      else if (key == "--refine")
        refine = std::stoi(value);
      else if (key == "--steps")
        n_steps = std::stoi(value);
      else if (key == "--threads")
        n_threads = std::stoi(value);
      else if (key == "--bond-strain")
        bond_strain = value;
      else if (key == "--energy-check" && (value == "on" || value == "off"))
        energy_check = value == "on";
      else
        {
          if (root)
            std::cerr << "unknown option " << key << "\n";
          return 1;
        }
    }
  MultithreadInfo::set_thread_limit(n_threads);
  // The libraries are mapped by now. File pages only grow while the run
  // executes more code, so the peak less this figure bounds the peak of the
  // process's own (anonymous) memory from above.
  const double file_memory_at_start = file_memory();

  // Scratch directory, the same name on every process.
  std::string scratch;
  if (root)
    {
      char name[] = "/tmp/perideal_benchmark_XXXXXX";
      scratch     = mkdtemp(name);
    }
  scratch = Utilities::MPI::broadcast(comm, scratch, 0);

  ParameterHandler prm;
  App::declare_all_parameters(prm);
  App::read_parameter_file(prm, file);
  prm.enter_subsection("Geometry");
  {
    const auto n =
      Base::parse_doubles(prm.get("Subdivisions"), "Geometry/Subdivisions", 3);
    std::ostringstream s;
    s << n[0] * refine << ", " << n[1] * refine << ", " << n[2] * refine;
    prm.set("Subdivisions", s.str());
  }
  prm.leave_subsection();
  prm.enter_subsection("Damage");
  if (bond_strain == "average")
    prm.set("Bond strain", "endpoint average");
  else if (bond_strain == "stretch")
    prm.set("Bond strain", "endpoint average with bond stretch");
  bond_strain = prm.get("Bond strain");
  prm.leave_subsection();
  prm.enter_subsection("Simulation");
  // The scene's step refined with the lattice (the same Courant number).
  const double scene_step = prm.get_double("Time step");
  prm.set("Time step", Base::to_string(scene_step / refine));
  prm.leave_subsection();
  if (!(scene_step > 0))
    {
      if (root)
        std::cerr << "the scene must set Simulation/Time step > 0\n";
      return 1;
    }
  prm.enter_subsection("Output");
  prm.set("Field formats", "none");
  prm.set("Directory", scratch);
  prm.leave_subsection();
  TimeIntegration::TimeLoopParameters run;
  run.parse_parameters(prm);

  std::ostringstream sink;
  TimerOutput        timer(sink, TimerOutput::never, TimerOutput::wall_times);
  MPI_Barrier(comm);
  Timer                       setup_clock;
  PD::PeridynamicRegion       region(prm, timer, comm);
  TimeIntegration::Integrator integrator({&region}, comm);
  const double                dt = run.time_step;
  integrator.initialize(dt);
  MPI_Barrier(comm);
  const double setup_seconds = setup_clock.wall_time();
  timer.reset();

  Timer                          clock;
  TimeIntegration::EnergyBalance balance;
  for (unsigned int n = 0; n < n_steps; ++n)
    {
      const bool exact =
        (n + 1) % TimeIntegration::EnergyCheck::exact_interval == 0;
      if (energy_check)
        integrator.request_strain_energy(exact);
      integrator.advance(n * dt, dt);
      if (energy_check)
        balance = integrator.energy_balance(dt, !exact);
    }
  MPI_Barrier(comm);
  const double seconds = clock.wall_time();

  // Figures for all processes together.
  const auto  &model   = region.get_model();
  const double n_nodes = model.get_nodes().n_global;
  const double n_bonds =
    Utilities::MPI::sum(double(model.get_bonds().n_bonds()), comm);
  const double memory     = Utilities::MPI::sum(peak_memory(), comm);
  const double max_memory = Utilities::MPI::max(peak_memory(), comm);
  const double own_memory = peak_memory() - file_memory_at_start;
  // Physical memory of all processes: each one's own pages, and the file
  // pages once (the processes run the same code from the same libraries).
  const double physical_memory = Utilities::MPI::sum(own_memory, comm) +
                                 Utilities::MPI::max(file_memory(), comm);
  const double max_own_memory = Utilities::MPI::max(own_memory, comm);
  const double pd_memory =
    Utilities::MPI::sum(double(model.memory_consumption()), comm);
  const unsigned long broken = region.n_broken_bonds();
  // Detached nodes have no intact bond: the bond passes skip them, while
  // the figures below count every directed bond.
  const unsigned long detached =
    Utilities::MPI::sum(static_cast<unsigned long>(std::count(
                          model.detached.begin(),
                          model.detached.begin() + model.get_nodes().n_owned,
                          std::uint8_t(1))),
                        comm);
  const auto sections = timer.get_summary_data(TimerOutput::total_wall_time);
  if (root)
    {
      const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(comm);
      std::cout << "processes " << n_ranks << ", threads per process "
                << n_threads << ": " << n_nodes << " nodes, " << n_bonds
                << " directed bonds, " << n_steps << " steps in " << seconds
                << " s; bond strain: " << bond_strain
                << "; energy check: " << (energy_check ? "on" : "off") << "\n"
                << "  directed bonds per second  "
                << n_bonds * n_steps / seconds / 1e6 << " million\n"
                << "  node-steps per second      "
                << n_nodes * n_steps / seconds / 1e6 << " million\n"
                << "  set-up                     " << setup_seconds << " s\n"
                << "  broken bonds at the end    " << broken << " (" << detached
                << " nodes detached)\n";
      if (energy_check)
        std::cout << "  energy balance at the end  " << balance.total()
                  << " J (kinetic " << balance.kinetic << ", strain "
                  << balance.strain << ", external work "
                  << balance.external_work << ")\n";
      std::cout << "  peak memory, all processes " << memory / 1048576.
                << " MiB (largest process " << max_memory / 1048576.
                << " MiB) = " << memory / n_nodes << " B per node, "
                << memory / n_bonds << " B per directed bond\n"
                << "  own memory, all processes  " << physical_memory / 1048576.
                << " MiB with the file pages once (largest process "
                << max_own_memory / 1048576.
                << " MiB without them): peak less the file pages mapped "
                   "at start\n"
                << "  PD data                    " << pd_memory / n_nodes
                << " B per node, " << pd_memory / n_bonds
                << " B per directed bond\n";
      for (const auto &[name, t] : sections)
        std::cout << "    " << name << ": " << t << " s\n";
      std::cout << std::flush;
      std::filesystem::remove_all(scratch);
    }
}
