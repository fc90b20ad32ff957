// The memory every PeriDeal process holds before it creates a node: the
// libraries' pages (deal.II with Trilinos, p4est, OpenCASCADE, gmsh, MPI
// and the rest, as the Debian packages link them) and MPI's start-up.
// It bounds what a second process can save: at P processes the total peak
// is at least the one-process peak plus (P - 1) times this floor.
//
// Usage: [mpirun -np P] process_floor
//
// Prints, per process, the peak resident memory (VmHWM), the resident
// pages of mapped files (RssFile) and the anonymous ones (RssAnon), read
// from /proc/self/status after MPI_Init, as pd_throughput reads them.

#include <deal.II/base/mpi.h>

#include "proc_status.h"

#include <iostream>
#include <sstream>
#include <string>

namespace
{
  /** A field of /proc/self/status in MiB. */
  double
  status_mib(const std::string &field)
  {
    return benchmarks::status_bytes(field) / 1048576.;
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                           comm = MPI_COMM_WORLD;
  std::ostringstream                       line;
  line << "process " << dealii::Utilities::MPI::this_mpi_process(comm)
       << ": peak " << status_mib("VmHWM:") << " MiB (file pages "
       << status_mib("RssFile:") << " MiB, anonymous " << status_mib("RssAnon:")
       << " MiB)\n";
  // Rank by rank, so that the lines do not interleave.
  const auto lines = dealii::Utilities::MPI::gather(comm, line.str(), 0);
  for (const auto &l : lines)
    std::cout << l;
  const double total = dealii::Utilities::MPI::sum(status_mib("VmHWM:"), comm);
  if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
    std::cout << "all processes: peak " << total << " MiB" << std::endl;
}
