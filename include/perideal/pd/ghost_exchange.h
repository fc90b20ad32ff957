#ifndef perideal_pd_ghost_exchange_h
#define perideal_pd_ghost_exchange_h

#include <perideal/pd/node_set.h>

#include <deal.II/base/mpi.h>

#include <cstring>
#include <map>
#include <type_traits>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * Copies the values of owned nodes into the ghost entries of the
     * processes whose nodes bond to them: each process sends to each of its
     * neighbours exactly the nodes that neighbour holds as ghosts. The
     * lists are set up once from the ghosts' Morton positions. With one
     * process it does nothing.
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
      MPI_Comm     comm;
      unsigned int n_ranks;
      /** Per neighbour process: our owned nodes it needs (local indices). */
      std::map<unsigned int, std::vector<unsigned int>> send_nodes;
      /** Per neighbour process: our ghosts it owns (local indices). */
      std::map<unsigned int, std::vector<unsigned int>> receive_nodes;
      mutable std::vector<std::vector<char>>            send_buffers;
      mutable std::vector<std::vector<char>>            receive_buffers;
    };



    template <typename T>
    void
    GhostExchange::update(std::vector<T> &values) const
    {
      static_assert(std::is_trivially_copyable<T>::value,
                    "ghost values are sent as bytes");
      if (n_ranks == 1)
        return;
      constexpr int            tag = 1793;
      std::vector<MPI_Request> requests;
      send_buffers.resize(send_nodes.size());
      receive_buffers.resize(receive_nodes.size());
      unsigned int k = 0;
      for (const auto &[rank, list] : receive_nodes)
        {
          receive_buffers[k].resize(list.size() * sizeof(T));
          requests.emplace_back();
          const int ierr = MPI_Irecv(receive_buffers[k].data(),
                                     receive_buffers[k].size(),
                                     MPI_BYTE,
                                     rank,
                                     tag,
                                     comm,
                                     &requests.back());
          AssertThrowMPI(ierr);
          ++k;
        }
      k = 0;
      for (const auto &[rank, list] : send_nodes)
        {
          std::vector<char> &buffer = send_buffers[k];
          buffer.resize(list.size() * sizeof(T));
          for (unsigned int i = 0; i < list.size(); ++i)
            std::memcpy(buffer.data() + i * sizeof(T),
                        static_cast<const void *>(&values[list[i]]),
                        sizeof(T));
          requests.emplace_back();
          const int ierr = MPI_Isend(buffer.data(),
                                     buffer.size(),
                                     MPI_BYTE,
                                     rank,
                                     tag,
                                     comm,
                                     &requests.back());
          AssertThrowMPI(ierr);
          ++k;
        }
      const int ierr =
        MPI_Waitall(requests.size(), requests.data(), MPI_STATUSES_IGNORE);
      AssertThrowMPI(ierr);
      k = 0;
      for (const auto &[rank, list] : receive_nodes)
        {
          (void)rank;
          for (unsigned int i = 0; i < list.size(); ++i)
            std::memcpy(static_cast<void *>(&values[list[i]]),
                        receive_buffers[k].data() + i * sizeof(T),
                        sizeof(T));
          ++k;
        }
    }
  } // namespace PD
} // namespace perideal

#endif
