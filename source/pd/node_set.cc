#include <perideal/pd/bond_families.h>
#include <perideal/pd/node_set.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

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

      std::vector<std::uint64_t> code(n);
      for (unsigned int c = 0; c < n; ++c)
        {
          std::uint64_t k[3];
          for (unsigned int d = 0; d < 3; ++d)
            k[d] = static_cast<std::uint64_t>(
              std::floor((centre[c][d] - lo[d]) / nodes.spacing + 0.5));
          code[c] = morton_code(k[0], k[1], k[2]);
        }
      std::vector<unsigned int> order(n);
      std::iota(order.begin(), order.end(), 0u);
      std::stable_sort(order.begin(), order.end(), [&](unsigned a, unsigned b) {
        return code[a] < code[b];
      });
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

      // All nodes with the owned ones first, to find the owned families.
      NodeSet candidates;
      candidates.spacing  = all.spacing;
      candidates.n_global = n;
      for (unsigned int p = 0; p < n; ++p)
        (owner[p] == rank ? candidates.owned_position :
                            candidates.ghost_position)
          .push_back(p);
      candidates.n_owned = candidates.owned_position.size();
      candidates.n_ghost = candidates.ghost_position.size();
      candidates.reference_position.resize(n);
      candidates.volume.resize(n);
      candidates.global_id.resize(n);
      for (unsigned int l = 0; l < n; ++l)
        {
          const unsigned int p             = candidates.position(l);
          candidates.reference_position[l] = all.reference_position[p];
          candidates.volume[l]             = all.volume[p];
          candidates.global_id[l]          = all.global_id[p];
        }
      const BondFamilies bonds =
        find_bond_families(candidates, horizon, InfluenceFunction());
      std::vector<bool> needed(n, false);
      for (const unsigned int j : bonds.neighbor)
        if (j >= candidates.n_owned)
          needed[candidates.position(j)] = true;

      NodeSet nodes;
      nodes.spacing        = all.spacing;
      nodes.n_global       = n;
      nodes.owned_position = candidates.owned_position;
      nodes.n_owned        = nodes.owned_position.size();
      for (unsigned int p = 0; p < n; ++p)
        if (needed[p])
          nodes.ghost_position.push_back(p);
      nodes.n_ghost = nodes.ghost_position.size();
      if (n_ranks > 1)
        nodes.owner = std::move(owner);
      for (unsigned int l = 0; l < nodes.n_local(); ++l)
        {
          const unsigned int p = nodes.position(l);
          nodes.reference_position.push_back(all.reference_position[p]);
          nodes.volume.push_back(all.volume[p]);
          nodes.global_id.push_back(all.global_id[p]);
          nodes.zone.push_back(all.zone[p]);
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
