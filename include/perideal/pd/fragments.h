#ifndef perideal_pd_fragments_h
#define perideal_pd_fragments_h

#include <perideal/pd/bond_families.h>
#include <perideal/pd/ghost_exchange.h>
#include <perideal/pd/node_set.h>

#include <deal.II/base/mpi.h>

#include <cstdint>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * Connected components of the graph of owned nodes joined by intact
     * bonds. Returns a component label per node (labels are the smallest
     * local index in the component).
     */
    std::vector<unsigned int>
    fragment_labels(const BondFamilies &bonds, const unsigned int n_owned);

    /**
     * The fragments of the whole body: connected components of the graph of
     * all nodes joined by intact bonds with more than a minimum number of
     * nodes.
     */
    struct Fragments
    {
      /** Number of fragments (on every process). */
      unsigned int n_fragments = 0;
      /**
       * Per owned node: the fragment number, 1 for the largest, 2 for the
       * next (ties: the one with the smaller global node id first), 0 for
       * nodes in pieces too small to count. Independent of the partition.
       */
      std::vector<unsigned int> fragment_of_node;
    };

    /**
     * The connected components of the bonds that cannot break: the intact
     * bonds with an end at a node marked permanent (a slaved node of a
     * coupling, whose bonds are protected). find_fragments() starts from
     * them and joins only the bonds between two other nodes; valid while
     * those bonds stay intact (no node has been detached).
     */
    struct PermanentComponents
    {
      /** Per local node: 1 if all its bonds are permanent (the mask the
       * components were made from, not a copy: it must outlive them). */
      const std::vector<std::uint8_t> *permanent = nullptr;
      /** Per local node: its root in the permanent bonds' components. */
      std::vector<unsigned int> root;
    };

    /** The components of the intact bonds of the owned nodes with an end
     * in @p permanent (one entry per local node; kept by reference). */
    PermanentComponents
    permanent_components(const NodeSet                   &nodes,
                         const BondFamilies              &bonds,
                         const std::vector<std::uint8_t> &permanent);

    /**
     * The storage of find_fragments(), kept from search to search: a search
     * then allocates nothing per node (at a million nodes 32 MB, whose
     * first touch would cost more than the search).
     */
    struct FragmentWorkspace
    {
      std::vector<unsigned int>  parent, root, count;
      std::vector<std::uint64_t> label, lowest;
    };

    /**
     * The fragments with more than @p minimum_size nodes, computed where
     * the nodes are: every component is labelled by the smallest global id
     * in it, found by alternating a union-find over each process's owned
     * and ghost nodes with a ghost exchange of the labels until no label
     * changes; the sizes are summed on a home process per label. Memory
     * and messages scale with the nodes of a process, not of the body.
     * Collective over the processes of @p ghosts (nullptr: one process).
     * With @p base, the union-find starts from its components and passes
     * over the bonds it holds (the same result, fewer bonds visited). With
     * @p workspace, its storage is used (and kept for the next search).
     */
    Fragments
    find_fragments(const NodeSet             &nodes,
                   const BondFamilies        &bonds,
                   const unsigned int         minimum_size,
                   const GhostExchange       *ghosts,
                   const PermanentComponents *base      = nullptr,
                   FragmentWorkspace         *workspace = nullptr);

    /** Number of components with more than @p minimum_size nodes. */
    unsigned int
    count_fragments(const BondFamilies &bonds,
                    const unsigned int  n_owned,
                    const unsigned int  minimum_size);
  } // namespace PD
} // namespace perideal

#endif
