#ifndef perideal_pd_subdomain_h
#define perideal_pd_subdomain_h

#include <perideal/pd/node_set.h>

#include <deal.II/base/point.h>

#include <cstdint>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * The part of the scene's lattice that a coupled peridynamic region
     * takes, by the lattice's active cell index: which cells are nodes,
     * the blending weight alpha of each (1 where only peridynamics acts),
     * which nodes are slaved (their motion is imposed by the finite
     * elements, their forces go back to them) and, for those, the process
     * that owns them (the owner of the finite element cell they sit in).
     * Slaved nodes have no mass and no unknowns of their own, and their
     * bonds never break.
     */
    struct Subdomain
    {
      /** The cells of the whole body's lattice, which the nodes are made
       * of (scene_cells()). */
      CellGeometry              cells;
      std::vector<std::uint8_t> contains;
      std::vector<double>       weight;
      std::vector<std::uint8_t> slaved;
      /** Owner of a slaved cell's node, -1 for the others. */
      std::vector<int> owner;
      /** The probe points this region samples. */
      std::vector<dealii::Point<3>> probes;
    };
  } // namespace PD
} // namespace perideal

#endif
