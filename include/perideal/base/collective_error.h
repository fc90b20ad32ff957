#ifndef perideal_base_collective_error_h
#define perideal_base_collective_error_h

#include <deal.II/base/mpi.h>

#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

namespace perideal
{
  namespace Base
  {
    /**
     * Every process's @p error (empty where all went well), on every
     * process of @p comm, or an empty vector if all are empty
     * (collective): one reduction of a flag in the usual case, the strings
     * gathered only after a failure.
     */
    inline std::vector<std::string>
    gather_errors(const MPI_Comm comm, const std::string &error)
    {
      if (dealii::Utilities::MPI::n_mpi_processes(comm) == 1)
        return error.empty() ? std::vector<std::string>() :
                               std::vector<std::string>{error};
      if (dealii::Utilities::MPI::max(error.empty() ? 0u : 1u, comm) == 0)
        return {};
      return dealii::Utilities::MPI::all_gather(comm, error);
    }

    /**
     * Run @p work on every process of @p comm; an exception thrown on any
     * of them is rethrown on all as a std::runtime_error with the first
     * process's message (collective): no process is left waiting in a
     * later collective call for one that failed, and every one exits
     * with the same error.
     */
    template <typename Work>
    void
    collectively(const MPI_Comm comm, Work &&work)
    {
      std::string error;
      try
        {
          work();
        }
      catch (const std::exception &e)
        {
          error = e.what();
          if (error.empty())
            error = "an error without a message";
        }
      for (const std::string &e : gather_errors(comm, error))
        if (!e.empty())
          throw std::runtime_error(e);
    }
  } // namespace Base
} // namespace perideal

#endif
