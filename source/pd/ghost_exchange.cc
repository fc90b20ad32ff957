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
      // Ask each owner for our ghosts, by Morton position.
      std::map<unsigned int, std::vector<unsigned int>> requests;
      for (unsigned int l = nodes.n_owned; l < nodes.n_local(); ++l)
        {
          const unsigned int p     = nodes.position(l);
          const unsigned int owner = nodes.owner[p];
          requests[owner].push_back(p);
          receive_nodes[owner].push_back(l);
        }
      const std::map<unsigned int, std::vector<unsigned int>> asked =
        dealii::Utilities::MPI::some_to_some(comm, requests);
      for (const auto &[rank, positions] : asked)
        for (const unsigned int p : positions)
          {
            const auto it = std::lower_bound(nodes.owned_position.begin(),
                                             nodes.owned_position.end(),
                                             p);
            AssertThrow(it != nodes.owned_position.end() && *it == p,
                        dealii::ExcMessage("ghost request for a node that "
                                           "this process does not own"));
            send_nodes[rank].push_back(it - nodes.owned_position.begin());
          }
    }
  } // namespace PD
} // namespace perideal
