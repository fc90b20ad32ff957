#include <perideal/pd/ghost_exchange.h>

#include <algorithm>

namespace perideal
{
  namespace PD
  {
    GhostExchange::GhostExchange(const NodeSet &nodes, const MPI_Comm comm)
      : comm(comm)
      , n_ranks(dealii::Utilities::MPI::n_mpi_processes(comm))
    {
      if (n_ranks == 1)
        return;
      std::vector<unsigned int> block_start(n_ranks + 1);
      for (unsigned int r = 0; r <= n_ranks; ++r)
        block_start[r] = block_begin(nodes.n_global, r, n_ranks);

      // Ask each owner for our ghosts, by Morton position.
      std::map<unsigned int, std::vector<unsigned int>> requests;
      for (unsigned int l = nodes.n_owned; l < nodes.n_local(); ++l)
        {
          const unsigned int p = nodes.position(l);
          const unsigned int owner =
            std::upper_bound(block_start.begin(), block_start.end(), p) -
            block_start.begin() - 1;
          requests[owner].push_back(p);
          receive_nodes[owner].push_back(l);
        }
      const std::map<unsigned int, std::vector<unsigned int>> asked =
        dealii::Utilities::MPI::some_to_some(comm, requests);
      for (const auto &[rank, positions] : asked)
        for (const unsigned int p : positions)
          {
            AssertThrow(p >= nodes.first_owned &&
                          p < nodes.first_owned + nodes.n_owned,
                        dealii::ExcMessage("ghost request for a node that "
                                           "this process does not own"));
            send_nodes[rank].push_back(p - nodes.first_owned);
          }
    }
  } // namespace PD
} // namespace perideal
