#ifndef perideal_base_collective_error_h
#define perideal_base_collective_error_h

#include <deal.II/base/mpi.h>

#include <exception>
#include <stdexcept>
#include <string>

namespace perideal
{
  namespace Base
  {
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
      for (const std::string &e :
           dealii::Utilities::MPI::all_gather(comm, error))
        if (!e.empty())
          throw std::runtime_error(e);
    }
  } // namespace Base
} // namespace perideal

#endif
