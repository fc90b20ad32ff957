#ifndef perideal_pd_node_set_h
#define perideal_pd_node_set_h

#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

#include <cstdint>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * The peridynamic nodes of this process: one per PD cell, at the cell
     * centre, carrying the cell volume. Local indices [0, n_owned) are the
     * nodes this process integrates, [n_owned, n_owned + n_ghost) copies of
     * neighbours' nodes within a horizon (none while the PD side runs on a
     * single process). Local order is a Morton (Z-order) curve through the
     * lattice, so that bond neighbours are close in memory; the global
     * identity is the cell's index in the whole mesh and does not depend on
     * the partition or the local order.
     */
    struct NodeSet
    {
      unsigned int n_owned = 0;
      unsigned int n_ghost = 0;

      std::vector<dealii::Point<3>> reference_position;
      std::vector<double>           volume;
      std::vector<std::uint64_t>    global_id;

      /** Lattice spacing: cube root of the smallest node volume [m]. */
      double spacing = 0;

      unsigned int
      n_local() const
      {
        return n_owned + n_ghost;
      }
    };

    /**
     * One node at the centre of every active cell of @p tria, in Morton
     * order (or in reverse Morton order if @p reverse_order, which tests use
     * to show that results do not depend on the local order).
     */
    NodeSet
    create_nodes(const dealii::Triangulation<3> &tria,
                 const bool                      reverse_order = false);

    /** Index of the owned node nearest to @p p, and its distance. */
    std::pair<unsigned int, double>
    nearest_node(const NodeSet &nodes, const dealii::Point<3> &p);
  } // namespace PD
} // namespace perideal

#endif
