#ifndef perideal_pd_node_set_h
#define perideal_pd_node_set_h

#include <perideal/geometry/zone.h>

#include <deal.II/base/point.h>
#include <deal.II/grid/tria.h>

#include <cmath>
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
     * other processes' nodes within a horizon of an owned node. All nodes
     * are numbered along a Morton (Z-order) curve through the lattice (the
     * "position" of a node), so that bond neighbours are close in memory;
     * each process holds its owned nodes in position order (a contiguous
     * block unless an owner was imposed, see distribute_nodes()), followed
     * by its ghosts in position order.
     * The global identity is the cell's index in the whole mesh and does
     * not depend on the partition or the local order.
     */
    struct NodeSet
    {
      unsigned int n_owned = 0;
      unsigned int n_ghost = 0;

      std::vector<dealii::Point<3>> reference_position;
      std::vector<double>           volume;
      std::vector<std::uint64_t>    global_id;
      /** The scene's zone of the node's cell (a Geometry::Zone). */
      std::vector<std::uint8_t> zone;

      /** Lattice spacing: cube root of the smallest node volume [m]. */
      double spacing = 0;

      /**
       * Whether the nodes are the centres of a lattice of equal cubic cells
       * (create_lattice_nodes(), or create_nodes() of such cells, in their
       * Morton order): the Morton code of a node is then that
       * of round((X - lattice_origin) / spacing), and the family search
       * finds the families in position order without a sort (MortonBins).
       */
      bool             lattice = false;
      dealii::Point<3> lattice_origin;

      /** The number of all nodes (of all processes). */
      unsigned int n_global = 0;
      /** Morton positions of the owned nodes (ascending). */
      std::vector<unsigned int> owned_position;
      /** Morton positions of the ghosts (entry k for local n_owned + k). */
      std::vector<unsigned int> ghost_position;
      /** The owning process of every position (empty: all on one). */
      std::vector<unsigned int> owner;

      /** Morton position of local node @p l: a partition-independent order. */
      unsigned int
      position(const unsigned int l) const
      {
        return l < n_owned ? owned_position[l] : ghost_position[l - n_owned];
      }

      unsigned int
      n_local() const
      {
        return n_owned + n_ghost;
      }
    };

    /**
     * One node at the centre of every active cell of @p tria, in Morton
     * order (or in reverse Morton order if @p reverse_order, which tests use
     * to show that results do not depend on the local order). If @p keep is
     * not empty, only the cells c with keep[c] (active cell index) become
     * nodes.
     */
    NodeSet
    create_nodes(const dealii::Triangulation<3>  &tria,
                 const bool                       reverse_order = false,
                 const std::vector<std::uint8_t> &keep          = {});

    /** Centre, volume and zone of every active cell of a mesh, by active
     * cell index. */
    struct CellGeometry
    {
      std::vector<dealii::Point<3>> centre;
      std::vector<double>           measure;
      std::vector<std::uint8_t>     zone;
    };

    /** The geometry of the active cells of @p tria. */
    CellGeometry
    cell_geometry(const dealii::Triangulation<3> &tria);

    /** create_nodes() from the cells' geometry instead of the mesh. */
    NodeSet
    create_nodes(const CellGeometry              &cells,
                 const bool                       reverse_order = false,
                 const std::vector<std::uint8_t> &keep          = {});

    /**
     * Keep the nodes of @p all (as made by create_nodes()) that process
     * @p rank out of @p n_ranks owns, and as ghosts the other nodes within
     * @p horizon of an owned one. A node whose entry of @p imposed_owner
     * (by position; may be empty) is a rank belongs to that rank; the
     * others are split in blocks of near-equal size along the positions.
     */
    NodeSet
    distribute_nodes(const NodeSet          &all,
                     const unsigned int      rank,
                     const unsigned int      n_ranks,
                     const double            horizon,
                     const std::vector<int> &imposed_owner = {});

    /** The lattice coordinate of @p x along @p d: the nearest whole number
     * of @p spacing from @p origin. The node positions, and the Morton bins
     * that rely on their order, all take it from here. */
    inline std::uint64_t
    lattice_coordinate(const dealii::Point<3> &x,
                       const dealii::Point<3> &origin,
                       const double            spacing,
                       const unsigned int      d)
    {
      return static_cast<std::uint64_t>(
        std::floor((x[d] - origin[d]) / spacing + 0.5));
    }

    /** Interleave the low 21 bits of three lattice coordinates (Morton
     * code): the order of the node positions. */
    std::uint64_t
    morton_code(const std::uint64_t a,
                const std::uint64_t b,
                const std::uint64_t c);

    /** First Morton position owned by @p rank: blocks of near-equal size. */
    inline unsigned int
    block_begin(const unsigned int n,
                const unsigned int rank,
                const unsigned int n_ranks)
    {
      return static_cast<unsigned int>(
        (static_cast<unsigned long long>(n) * rank) / n_ranks);
    }

    /** The owned nodes of @p nodes in @p zone, in local order. */
    std::vector<unsigned int>
    nodes_in_zone(const NodeSet &nodes, const Geometry::Zone zone);

    /** Index of the local node nearest to @p p, and its distance. */
    std::pair<unsigned int, double>
    nearest_node(const NodeSet &nodes, const dealii::Point<3> &p);
  } // namespace PD
} // namespace perideal

#endif
