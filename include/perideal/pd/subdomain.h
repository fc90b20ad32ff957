#ifndef perideal_pd_subdomain_h
#define perideal_pd_subdomain_h

#include <perideal/pd/node_set.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/point.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * The part of the scene's lattice that a coupled peridynamic region
     * takes: its cells only, in the order of the whole body's cells, each
     * with its index among them (global_id, ascending: the node's global
     * identity), its blending weight alpha (1 where only peridynamics
     * acts), whether its node is slaved (its motion is imposed by the
     * finite elements, its forces go back to them) and, for those, the
     * process that owns it (the owner of the finite element cell it sits
     * in). Slaved nodes have no mass and no unknowns of their own, and
     * their bonds never break. Nothing is held for the cells beyond the
     * part.
     */
    struct Subdomain
    {
      CellGeometry               cells;
      std::vector<std::uint64_t> global_id;
      std::vector<double>        weight;
      std::vector<std::uint8_t>  slaved;
      /** Owner of a slaved cell's node, -1 for the others. */
      std::vector<int> owner;
      /** The probe points this region samples. */
      std::vector<dealii::Point<3>> probes;

      /** The entry of the cell with global identity @p id (one of the
       * part's). */
      std::size_t
      index_of(const std::uint64_t id) const
      {
        const auto it =
          std::lower_bound(global_id.begin(), global_id.end(), id);
        Assert(it != global_id.end() && *it == id,
               dealii::ExcMessage("a cell outside the peridynamic part"));
        return it - global_id.begin();
      }
    };
  } // namespace PD
} // namespace perideal

#endif
