#ifndef perideal_damage_fragments_h
#define perideal_damage_fragments_h

#include <perideal/pd/bond_families.h>
#include <perideal/pd/node_set.h>

#include <deal.II/base/mpi.h>

#include <vector>

namespace perideal
{
  namespace Damage
  {
    /**
     * Connected components of the graph of owned nodes joined by intact
     * bonds. Returns a component label per node (labels are the smallest
     * local index in the component).
     */
    std::vector<unsigned int>
    fragment_labels(const PD::BondFamilies &bonds, const unsigned int n_owned);

    /**
     * The fragments of the whole body: connected components of the graph of
     * all nodes joined by intact bonds with more than a minimum number of
     * nodes.
     */
    struct Fragments
    {
      /** Number of fragments. */
      unsigned int n_fragments = 0;
      /**
       * Per global (Morton) position: the fragment number, 1 for the
       * largest, 2 for the next (ties: the one with the smaller first
       * position first), 0 for nodes in pieces too small to count.
       * Independent of the partition.
       */
      std::vector<unsigned int> fragment_of_position;
    };

    /**
     * The fragments with more than @p minimum_size nodes, over all
     * processes of @p comm (each contributes the bonds of its owned nodes;
     * rank 0 merges). The result is valid on rank 0 only.
     */
    Fragments
    find_fragments(const PD::NodeSet      &nodes,
                   const PD::BondFamilies &bonds,
                   const unsigned int      minimum_size,
                   const MPI_Comm          comm);

    /** find_fragments().n_fragments. */
    unsigned int
    count_fragments(const PD::NodeSet      &nodes,
                    const PD::BondFamilies &bonds,
                    const unsigned int      minimum_size,
                    const MPI_Comm          comm);

    /** Number of components with more than @p minimum_size nodes. */
    unsigned int
    count_fragments(const PD::BondFamilies &bonds,
                    const unsigned int      n_owned,
                    const unsigned int      minimum_size);
  } // namespace Damage
} // namespace perideal

#endif
