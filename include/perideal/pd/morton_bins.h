#ifndef perideal_pd_morton_bins_h
#define perideal_pd_morton_bins_h

#include <perideal/pd/node_set.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * The neighbours of a node of a cubic lattice in the order of their
     * Morton positions, without a sort. The bins are blocks of 2 x 2 x 2
     * lattice cells aligned to the Morton code, so the code of a node is
     * its bin's code followed by three bits: the nodes of a bin are
     * contiguous in position, and a bin's nodes all come before those of
     * any bin of larger code. Visiting the bins around a node in the order
     * of their codes (sorted once per bin, for its eight nodes), each bin's
     * nodes in position order, gives the family in position order.
     *
     * Only for nodes that NodeSet::lattice marks (create_lattice_nodes()
     * of cubic cells); the test that decides a bond is the family
     * search's.
     */
    class MortonBins
    {
    public:
      MortonBins(const NodeSet &nodes, double horizon);

      /** An upper bound of the candidates of one node. */
      std::size_t
      max_candidates() const;

      /**
       * Write the local nodes j != i within the horizon of owned node
       * @p i (squared distance at most @p limit2, the sum of
       * Point::distance_square()) to @p found, in position order; return
       * their number. @p found has room for max_candidates().
       */
      std::size_t
      gather(unsigned int i, double limit2, std::uint64_t *found);

    private:
      const NodeSet &nodes;
      /** Lattice index of every local node. */
      std::vector<std::array<std::uint32_t, 3>> index;
      /** Bins over the local nodes' box: first bin and size per direction. */
      std::array<std::uint32_t, 3> first_bin, n_bins;
      std::vector<unsigned int>    bin_start, bin_nodes;
      /** The horizon in lattice cells: whole cells along a direction, and
       * squared (with a margin). */
      std::uint32_t reach;
      double        reach_squared;

      /** The window of the bin last asked for: its bins, and (code, entry)
       * for each, in the order of codes. */
      struct WindowBin
      {
        std::size_t                  bin;
        std::array<std::uint32_t, 3> at;
      };
      std::size_t            window_of = ~std::size_t(0);
      std::vector<WindowBin> window_bins;
      std::vector<std::pair<std::uint64_t, std::size_t>> window;

      std::size_t
      bin_of(const std::array<std::uint32_t, 3> &b) const
      {
        return (b[0] - first_bin[0]) +
               std::size_t(n_bins[0]) *
                 ((b[1] - first_bin[1]) +
                  std::size_t(n_bins[1]) * (b[2] - first_bin[2]));
      }
    };
  } // namespace PD
} // namespace perideal

#endif
