#ifndef perideal_app_memory_estimate_h
#define perideal_app_memory_estimate_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <string>

namespace perideal
{
  namespace App
  {
    /**
     * The memory a scene will need, from its parameters alone (no mesh or
     * node list is built), so that a scene that cannot fit stops with a
     * clear message before its first large allocation.
     *
     * The figures per bond and node come from the measured peak of the
     * notched bar at 1.07 M nodes (doc/performance.md, "Memory"); those per
     * finite element cell and degree of freedom from the FE bar. The
     * estimate is meant to be within some 20% for the shipped kinds of
     * scene, and rather above than below.
     */
    struct MemoryEstimate
    {
      /** Peridynamic nodes of the whole body. */
      double pd_nodes = 0;
      /** Directed bonds of the whole body (full families: the arrays are
       * reserved for them). */
      double bonds = 0;
      /** Finite element cells and degrees of freedom. */
      double fe_cells = 0;
      double fe_dofs  = 0;
      /** Bytes over all processes, and on the largest process. */
      double bytes             = 0;
      double bytes_per_process = 0;
      /** Largest number of bonds on one process (an unsigned int indexes
       * them). */
      double bonds_per_process = 0;

      /** "1.2 GB (16900 nodes, ~1.9e+06 bonds)", for the header. */
      std::string
      summary() const;
    };

    /**
     * Estimate the memory of the scene in @p prm (Simulation/Model,
     * Geometry, Peridynamics, Finite elements, Coupling) on @p n_processes
     * processes. Reads a mesh file's coarse mesh; parse errors are
     * InputErrors naming the parameter.
     */
    MemoryEstimate
    estimate_memory(dealii::ParameterHandler &prm,
                    const unsigned int        n_processes);

    /**
     * The bytes this process may still allocate: the smallest of
     * MemAvailable (/proc/meminfo) and the cgroup's limit less its usage,
     * each shared by @p processes_on_machine processes, and of the address
     * space and data limits (ulimit -v, -d) less what the process has.
     * Infinity if none is known.
     */
    double
    available_memory(const unsigned int processes_on_machine);

    /** @p bytes as "1.2 GB", "350 MB" (powers of 1000). */
    std::string
    format_bytes(const double bytes);

    /**
     * Estimate the scene's memory, print the header line ("  memory
     * estimate        ...") on rank 0 of @p comm to @p out, and throw the
     * same InputError naming Geometry/Subdivisions on every process if the
     * scene does not fit the memory available to some process, or has
     * more nodes or bonds than the indices count.
     */
    void
    check_memory(dealii::ParameterHandler &prm,
                 const MPI_Comm            comm,
                 std::ostream             &out);
  } // namespace App
} // namespace perideal

#endif
