#ifndef perideal_pd_bond_families_h
#define perideal_pd_bond_families_h

#include <perideal/pd/influence_function.h>
#include <perideal/pd/node_set.h>

#include <deal.II/base/bounding_box.h>

#include <cstdint>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * The families H_i of the owned nodes, stored flat (compressed rows):
     * the bonds of node i are the entries [offset[i], offset[i+1]), sorted
     * by the neighbours' Morton positions (NodeSet::position()), an order
     * that does not depend on the partition. Each entry is a directed bond
     * i->j.
     */
    struct BondFamilies
    {
      std::vector<unsigned int> offset;
      /** Local index of the other end j. */
      std::vector<unsigned int> neighbor;
      /** w(|xi|) V_j of the intact bond. */
      std::vector<double> influence_volume;
      /**
       * mu w(|xi|) V_j: the weight every bond sum uses. Breaking a bond
       * sets it to zero, so the hot loops need no branch on bond status.
       */
      std::vector<double> weight;
      /** Bond status mu (1 intact, 0 broken; breaking is irreversible). */
      std::vector<std::uint8_t> intact;
      /** Index of the reverse bond j->i, or invalid if j is a ghost. */
      std::vector<unsigned int> reverse;

      std::size_t
      n_bonds() const
      {
        return neighbor.size();
      }

      /** Break bond @p b and its reverse. */
      void
      break_bond(const unsigned int b)
      {
        intact[b]            = 0;
        weight[b]            = 0;
        const unsigned int r = reverse[b];
        if (r != static_cast<unsigned int>(-1))
          {
            intact[r] = 0;
            weight[r] = 0;
          }
      }
    };

    /**
     * Whether the straight segment from @p a to @p b passes through the
     * open interior of @p box (slab test). A segment that only touches the
     * box surface, or runs along it, does not.
     */
    bool
    segment_crosses_box(const dealii::Point<3>       &a,
                        const dealii::Point<3>       &b,
                        const dealii::BoundingBox<3> &box);

    /**
     * All pairs within @p horizon (|xi| <= horizon (1 + 1e-10)) by a cell
     * list with bins of one horizon: O(N) for a bounded family size.
     *
     * Material on the two sides of a void does not interact: a pair whose
     * connecting segment passes through one of the boxes @p voids (the
     * scene's notches) is not a bond. Without this, bonds longer than a
     * notch is wide would bridge it and hold its faces together.
     */
    BondFamilies
    find_bond_families(const NodeSet                             &nodes,
                       const double                               horizon,
                       const InfluenceFunction                   &influence,
                       const std::vector<dealii::BoundingBox<3>> &voids = {});
  } // namespace PD
} // namespace perideal

#endif
