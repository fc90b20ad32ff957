#ifndef perideal_pd_ghost_exchange_h
#define perideal_pd_ghost_exchange_h

#include <perideal/pd/node_set.h>

#include <deal.II/base/mpi.h>

#include <cstring>
#include <type_traits>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * Copies the values of owned nodes into the ghost entries of the other
     * processes. In this version every process holds every node, so one
     * all-gather per field does it; a neighbour-only exchange replaces it
     * when the node set itself is distributed. With one process it does
     * nothing.
     */
    class GhostExchange
    {
    public:
      GhostExchange(const NodeSet &nodes, const MPI_Comm comm);

      /** Fill entries [n_owned, n_local) of @p values from their owners. */
      template <typename T>
      void
      update(std::vector<T> &values) const;

      MPI_Comm
      get_communicator() const
      {
        return comm;
      }

      unsigned int
      n_processes() const
      {
        return n_ranks;
      }

    private:
      MPI_Comm                  comm;
      unsigned int              n_ranks;
      unsigned int              n_owned, n_global, first_owned;
      std::vector<unsigned int> block_start; ///< per rank, and the end
      mutable std::vector<char> buffer;
    };



    template <typename T>
    void
    GhostExchange::update(std::vector<T> &values) const
    {
      static_assert(std::is_trivially_copyable<T>::value,
                    "ghost values are sent as bytes");
      if (n_ranks == 1)
        return;
      std::vector<int> counts(n_ranks), displacements(n_ranks);
      for (unsigned int r = 0; r < n_ranks; ++r)
        {
          counts[r]        = (block_start[r + 1] - block_start[r]) * sizeof(T);
          displacements[r] = block_start[r] * sizeof(T);
        }
      buffer.resize(static_cast<std::size_t>(n_global) * sizeof(T));
      const int ierr = MPI_Allgatherv(values.data(),
                                      n_owned * sizeof(T),
                                      MPI_BYTE,
                                      buffer.data(),
                                      counts.data(),
                                      displacements.data(),
                                      MPI_BYTE,
                                      comm);
      AssertThrowMPI(ierr);
      // Local l holds position (l + first_owned) mod n_global.
      for (unsigned int l = n_owned; l < n_global; ++l)
        {
          unsigned int p = l + first_owned;
          if (p >= n_global)
            p -= n_global;
          std::memcpy(static_cast<void *>(&values[l]),
                      buffer.data() + static_cast<std::size_t>(p) * sizeof(T),
                      sizeof(T));
        }
    }
  } // namespace PD
} // namespace perideal

#endif
