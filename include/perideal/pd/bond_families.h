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
     * i->j, and an owned j holds the reverse bond j->i (the families are
     * symmetric to the bit).
     */
    struct BondFamilies
    {
      std::vector<unsigned int> offset;
      /** Local index of the other end j. */
      std::vector<unsigned int> neighbor;
      /**
       * Whether the weights mu w(|xi|) V_j are stored per bond (in
       * weight): only for an influence function that varies with |xi|.
       * With the constant one (the paper's, w = 1) the weight is mu V_j,
       * read from the bond status and the node volume: 8 bytes per bond
       * fewer to hold and to stream through every bond loop, and the
       * same value to the bit.
       */
      bool per_bond_weights = false;
      /**
       * mu w(|xi|) V_j per bond when per_bond_weights (else empty).
       * Breaking a bond sets it to zero.
       */
      std::vector<double> weight;
      /** Bond status mu (1 intact, 0 broken; breaking is irreversible). */
      std::vector<std::uint8_t> intact;
      /**
       * Per owned node, sum_j w(|xi|) V_j over the initial family (the
       * denominator of the damage); per node, so that no per-bond copy of
       * the intact weights is kept.
       */
      std::vector<double> family_volume;

      std::size_t
      n_bonds() const
      {
        return neighbor.size();
      }

      /** mu V_j: the weight of bond @p b with the constant influence
       * function (@p volume: the node volumes). */
      struct StatusWeights
      {
        const std::uint8_t *intact;
        const double       *volume;
        double
        operator()(const unsigned int b, const unsigned int j) const
        {
          return intact[b] ? volume[j] : 0.;
        }
      };

      /** The stored weight of bond @p b. */
      struct StoredWeights
      {
        const double *weight;
        double
        operator()(const unsigned int b, const unsigned int /*j*/) const
        {
          return weight[b];
        }
      };

      /**
       * Call @p f with the weights as a function w(b, j) of the bond and
       * its neighbour, StatusWeights or StoredWeights: the bond loops are
       * compiled for each, with no test per bond of which one applies.
       */
      template <typename Function>
      void
      visit_weights(const std::vector<double> &volume, const Function &f) const
      {
        if (per_bond_weights)
          f(StoredWeights{weight.data()});
        else
          f(StatusWeights{intact.data(), volume.data()});
      }

      /** mu w(|xi|) V_j of bond @p b (@p volume: the node volumes). */
      double
      weight_of(const unsigned int b, const std::vector<double> &volume) const
      {
        const unsigned int j = neighbor[b];
        return per_bond_weights ?
                 StoredWeights{weight.data()}(b, j) :
                 StatusWeights{intact.data(), volume.data()}(b, j);
      }

      /** Mark bond @p b broken: its status and, if stored, its weight. */
      void
      mark_broken(const unsigned int b)
      {
        intact[b] = 0;
        if (per_bond_weights)
          weight[b] = 0;
      }

      /** Give a bond whose status was set to broken its weight of zero
       * (stored weights only; the status is the weight otherwise). */
      void
      clear_weight_if_broken(const unsigned int b)
      {
        if (per_bond_weights && !intact[b])
          weight[b] = 0;
      }

      /**
       * Break bond @p b of owned node @p i and, if j is owned, its reverse
       * j->i, found in j's family (breaking is rare: a scan of one family
       * costs less than a reverse index kept for every bond).
       */
      void
      break_bond(const unsigned int i,
                 const unsigned int b,
                 const unsigned int n_owned)
      {
        mark_broken(b);
        const unsigned int j = neighbor[b];
        if (j >= n_owned)
          return;
        for (unsigned int r = offset[j]; r < offset[j + 1]; ++r)
          if (neighbor[r] == i)
            {
              mark_broken(r);
              return;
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
