#include <perideal/pd/cell_list.h>
#include <perideal/pd/node_set.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace perideal
{
  namespace PD
  {
    std::uint64_t
    morton_code(const std::uint64_t a,
                const std::uint64_t b,
                const std::uint64_t c)
    {
      auto spread = [](std::uint64_t x) {
        x &= 0x1fffff;
        x = (x | x << 32) & 0x1f00000000ffffULL;
        x = (x | x << 16) & 0x1f0000ff0000ffULL;
        x = (x | x << 8) & 0x100f00f00f00f00fULL;
        x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
        x = (x | x << 2) & 0x1249249249249249ULL;
        return x;
      };
      return spread(a) | (spread(b) << 1) | (spread(c) << 2);
    }



    NodeSet
    create_nodes(const dealii::Triangulation<3>  &tria,
                 const bool                       reverse_order,
                 const std::vector<std::uint8_t> &keep)
    {
      return create_nodes(cell_geometry(tria), reverse_order, keep);
    }



    CellGeometry
    cell_geometry(const dealii::Triangulation<3> &tria)
    {
      CellGeometry cells;
      cells.centre.resize(tria.n_active_cells());
      cells.measure.resize(tria.n_active_cells());
      cells.zone.resize(tria.n_active_cells());
      for (const auto &cell : tria.active_cell_iterators())
        {
          const unsigned int c = cell->active_cell_index();
          cells.centre[c]      = cell->center();
          cells.measure[c]     = cell->measure();
          cells.zone[c]        = static_cast<std::uint8_t>(cell->material_id());
        }
      return cells;
    }



    NodeSet
    create_nodes(const CellGeometry              &cells,
                 const bool                       reverse_order,
                 const std::vector<std::uint8_t> &keep)
    {
      // Cell index of each node (all cells, or the kept ones).
      const unsigned int        n_cells = cells.centre.size();
      std::vector<unsigned int> cell_of;
      for (unsigned int c = 0; c < n_cells; ++c)
        if (keep.empty() || keep[c])
          cell_of.push_back(c);
      const unsigned int            n = cell_of.size();
      std::vector<dealii::Point<3>> centre(n);
      std::vector<double>           measure(n);
      std::vector<std::uint8_t>     zone(n);
      dealii::Point<3>              lo(std::numeric_limits<double>::max(),
                          std::numeric_limits<double>::max(),
                          std::numeric_limits<double>::max());
      double min_volume = std::numeric_limits<double>::max();
      for (unsigned int c = 0; c < n; ++c)
        {
          centre[c]  = cells.centre[cell_of[c]];
          measure[c] = cells.measure[cell_of[c]];
          zone[c]    = cells.zone[cell_of[c]];
          min_volume = std::min(min_volume, measure[c]);
          for (unsigned int d = 0; d < 3; ++d)
            lo[d] = std::min(lo[d], centre[c][d]);
        }

      NodeSet nodes;
      nodes.n_owned  = n;
      nodes.n_global = n;
      nodes.spacing  = std::cbrt(min_volume);
      nodes.owned_position.resize(n);
      std::iota(nodes.owned_position.begin(), nodes.owned_position.end(), 0u);

      // (code, cell) sorted: equal codes keep the cell order, as a stable
      // sort by the code would.
      std::vector<std::pair<std::uint64_t, unsigned int>> code(n);
      for (unsigned int c = 0; c < n; ++c)
        {
          std::uint64_t k[3];
          for (unsigned int d = 0; d < 3; ++d)
            k[d] = lattice_coordinate(centre[c], lo, nodes.spacing, d);
          code[c] = {morton_code(k[0], k[1], k[2]), c};
        }
      std::sort(code.begin(), code.end());
      // Cubes of one size, centred on the grid from lo: the Morton bins of
      // the family search apply (their code is the one sorted here).
      nodes.lattice        = !reverse_order && n > 0;
      nodes.lattice_origin = lo;
      for (unsigned int c = 0; c < n && nodes.lattice; ++c)
        {
          nodes.lattice =
            std::abs(measure[c] - min_volume) <= 1e-9 * min_volume;
          for (unsigned int d = 0; d < 3; ++d)
            {
              const double k = (centre[c][d] - lo[d]) / nodes.spacing;
              nodes.lattice =
                nodes.lattice && std::abs(k - std::round(k)) <= 1e-6;
            }
        }
      std::vector<unsigned int> order(n);
      for (unsigned int i = 0; i < n; ++i)
        order[i] = code[i].second;
      if (reverse_order)
        std::reverse(order.begin(), order.end());

      nodes.reference_position.resize(n);
      nodes.volume.resize(n);
      nodes.global_id.resize(n);
      nodes.zone.resize(n);
      for (unsigned int i = 0; i < n; ++i)
        {
          nodes.reference_position[i] = centre[order[i]];
          nodes.volume[i]             = measure[order[i]];
          nodes.global_id[i]          = cell_of[order[i]];
          nodes.zone[i]               = zone[order[i]];
        }
      return nodes;
    }



    namespace
    {
      /**
       * Whether each node of @p all that @p rank does not own lies within
       * @p horizon of one it owns: the test of find_bond_families() (the
       * same bins, the same sum, |bin offset| <= 2 in each direction)
       * seen from the other end, so the set is exactly the neighbours the
       * owned families would have without voids, without building them.
       * Bins more than two bins from every owned node are passed over.
       */
      std::vector<std::uint8_t>
      within_reach(const NodeSet                   &all,
                   const std::vector<unsigned int> &owner,
                   const unsigned int               rank,
                   const double                     horizon)
      {
        const unsigned int        n = all.n_global;
        std::vector<std::uint8_t> reached(n, 0);
        if (std::all_of(owner.begin(), owner.end(), [rank](unsigned int r) {
              return r == rank;
            }))
          return reached;
        const auto    &X = all.reference_position;
        const CellList cells(X, n, 0.5 * horizon);
        const double   limit2 = std::pow(horizon * (1 + 1e-10), 2);
        const auto    &n_bins = cells.n_bins;

        // The bins within two of a bin with an owned node: dilate the
        // owned bins by two along each direction in turn.
        std::vector<std::uint8_t> near(cells.n_total_bins(), 0);
        for (unsigned int p = 0; p < n; ++p)
          if (owner[p] == rank)
            near[cells.bin(cells.coordinate(X[p], 0),
                           cells.coordinate(X[p], 1),
                           cells.coordinate(X[p], 2))] = 1;
        std::vector<std::uint8_t> dilated(near.size());
        for (unsigned int d = 0; d < 3; ++d)
          {
            const std::size_t stride = d == 0 ? 1 :
                                       d == 1 ? n_bins[0] :
                                                n_bins[0] * n_bins[1];
            for (std::size_t b = 0; b < near.size(); ++b)
              {
                const long k = static_cast<long>(
                  (b / stride) % static_cast<std::size_t>(n_bins[d]));
                std::uint8_t any = 0;
                for (long o = std::max(0L, k - 2);
                     o <= std::min(n_bins[d] - 1, k + 2);
                     ++o)
                  any |= near[b + (o - k) * static_cast<long>(stride)];
                dilated[b] = any;
              }
            near.swap(dilated);
          }

        for (unsigned int q = 0; q < n; ++q)
          {
            if (owner[q] == rank)
              continue;
            const long bx = cells.coordinate(X[q], 0),
                       by = cells.coordinate(X[q], 1),
                       bz = cells.coordinate(X[q], 2);
            if (!near[cells.bin(bx, by, bz)])
              continue;
            bool found = false;
            for (long z = std::max(0L, bz - 2);
                 !found && z <= std::min(n_bins[2] - 1, bz + 2);
                 ++z)
              for (long y = std::max(0L, by - 2);
                   !found && y <= std::min(n_bins[1] - 1, by + 2);
                   ++y)
                {
                  const std::size_t first =
                    cells.bin_start[cells.bin(std::max(0L, bx - 2), y, z)];
                  const std::size_t last =
                    cells.bin_start
                      [cells.bin(std::min(n_bins[0] - 1, bx + 2), y, z) + 1];
                  for (std::size_t k = first; !found && k < last; ++k)
                    {
                      const unsigned int i = cells.bin_points[k];
                      // The family search's sum, from the owned end.
                      const double d0 = X[i][0] - X[q][0],
                                   d1 = X[i][1] - X[q][1],
                                   d2 = X[i][2] - X[q][2];
                      found           = owner[i] == rank &&
                              d0 * d0 + d1 * d1 + d2 * d2 <= limit2;
                    }
                }
            reached[q] = found;
          }
        return reached;
      }
    } // namespace



    NodeSet
    distribute_nodes(const NodeSet          &all,
                     const unsigned int      rank,
                     const unsigned int      n_ranks,
                     const double            horizon,
                     const std::vector<int> &imposed_owner)
    {
      const unsigned int n = all.n_global;

      // The owner of every position: imposed, or blocks of the rest.
      std::vector<unsigned int> owner(n);
      std::vector<unsigned int> free_positions;
      for (unsigned int p = 0; p < n; ++p)
        if (imposed_owner.empty() || imposed_owner[p] < 0)
          free_positions.push_back(p);
        else
          owner[p] = imposed_owner[p];
      const unsigned int n_free = free_positions.size();
      for (unsigned int r = 0; r < n_ranks; ++r)
        for (unsigned int k = block_begin(n_free, r, n_ranks);
             k < block_begin(n_free, r + 1, n_ranks);
             ++k)
          owner[free_positions[k]] = r;

      // The ghosts: the other processes' nodes within the horizon of an
      // owned node, by the family search's test on the same bins, from
      // the ghost's side (without the voids, which only cut bonds).
      const std::vector<std::uint8_t> needed =
        within_reach(all, owner, rank, horizon);

      NodeSet nodes;
      nodes.spacing        = all.spacing;
      nodes.lattice        = all.lattice;
      nodes.lattice_origin = all.lattice_origin;
      nodes.n_global       = n;
      for (unsigned int p = 0; p < n; ++p)
        if (owner[p] == rank)
          nodes.owned_position.push_back(p);
        else if (needed[p])
          nodes.ghost_position.push_back(p);
      nodes.n_owned = nodes.owned_position.size();
      nodes.n_ghost = nodes.ghost_position.size();
      if (n_ranks > 1)
        nodes.owner = std::move(owner);
      const unsigned int n_local = nodes.n_local();
      nodes.reference_position.resize(n_local);
      nodes.volume.resize(n_local);
      nodes.global_id.resize(n_local);
      nodes.zone.resize(n_local);
      for (unsigned int l = 0; l < n_local; ++l)
        {
          const unsigned int p        = nodes.position(l);
          nodes.reference_position[l] = all.reference_position[p];
          nodes.volume[l]             = all.volume[p];
          nodes.global_id[l]          = all.global_id[p];
          nodes.zone[l]               = all.zone[p];
        }
      return nodes;
    }



    std::vector<unsigned int>
    nodes_in_zone(const NodeSet &nodes, const Geometry::Zone zone)
    {
      std::vector<unsigned int> selected;
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        if (nodes.zone[i] == static_cast<std::uint8_t>(zone))
          selected.push_back(i);
      return selected;
    }



    std::pair<unsigned int, double>
    nearest_node(const NodeSet &nodes, const dealii::Point<3> &p)
    {
      unsigned int best   = 0;
      double       best_d = std::numeric_limits<double>::max();
      for (unsigned int i = 0; i < nodes.n_local(); ++i)
        {
          const double d = nodes.reference_position[i].distance_square(p);
          // Ties go to the smaller global identity: independent of order.
          if (d < best_d ||
              (d == best_d && nodes.global_id[i] < nodes.global_id[best]))
            {
              best   = i;
              best_d = d;
            }
        }
      return {best, std::sqrt(best_d)};
    }
  } // namespace PD
} // namespace perideal
