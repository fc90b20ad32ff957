#include <perideal/pd/ghost_exchange.h>

namespace perideal
{
  namespace PD
  {
    GhostExchange::GhostExchange(const NodeSet &nodes, const MPI_Comm comm)
      : comm(comm)
      , n_ranks(dealii::Utilities::MPI::n_mpi_processes(comm))
      , n_owned(nodes.n_owned)
      , n_global(nodes.n_global)
      , first_owned(nodes.first_owned)
    {
      block_start.resize(n_ranks + 1);
      for (unsigned int r = 0; r <= n_ranks; ++r)
        block_start[r] = block_begin(n_global, r, n_ranks);
      AssertThrow(
        n_ranks == 1 ||
          (nodes.n_local() == n_global &&
           block_start[dealii::Utilities::MPI::this_mpi_process(comm)] ==
             first_owned),
        dealii::ExcMessage("node set and partition disagree"));
    }
  } // namespace PD
} // namespace perideal
