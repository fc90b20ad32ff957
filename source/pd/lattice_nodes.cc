#include <perideal/base/huge_pages.h>
#include <perideal/base/input_error.h>
#include <perideal/pd/lattice_nodes.h>

#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace perideal
{
  namespace PD
  {
    bool
    is_lattice_scene(const Geometry::Scene &scene)
    {
      return scene.is_box() && scene.get_global_refinements() == 0;
    }



    namespace
    {
      /**
       * The cells of GridGenerator::subdivided_hyper_rectangle() without
       * the mesh: vertex coordinates, centres and volumes computed as deal.II
       * computes them for that mesh (same bits), cells numbered
       * lexicographically with x fastest, as the generator numbers them.
       */
      class Lattice
      {
      public:
        explicit Lattice(const Geometry::Scene &scene)
        {
          const auto corners = scene.get_box().get_boundary_points();
          for (unsigned int d = 0; d < 3; ++d)
            {
              n[d]     = scene.get_subdivisions()[d];
              lower[d] = corners.first[d];
              delta[d] = (corners.second[d] - corners.first[d]) / n[d];
            }
          vertices.resize(8);
        }

        std::size_t
        n_cells() const
        {
          return std::size_t(n[0]) * n[1] * n[2];
        }

        std::array<unsigned int, 3>
        index(const std::size_t c) const
        {
          return {{static_cast<unsigned int>(c % n[0]),
                   static_cast<unsigned int>((c / n[0]) % n[1]),
                   static_cast<unsigned int>(c / (std::size_t(n[0]) * n[1]))}};
        }

        std::size_t
        cell(const unsigned int x,
             const unsigned int y,
             const unsigned int z) const
        {
          return x + std::size_t(n[0]) * (y + std::size_t(n[1]) * z);
        }

        double
        vertex(const unsigned int d, const unsigned int k) const
        {
          return lower[d] + k * delta[d];
        }

        /** TriaAccessor::center(): the mean of the eight vertices, summed
         * in deal.II's vertex order. */
        dealii::Point<3>
        centre(const std::array<unsigned int, 3> &k) const
        {
          dealii::Point<3> p;
          for (unsigned int v = 0; v < 8; ++v)
            {
              const unsigned int o[3] = {v & 1u, (v >> 1) & 1u, (v >> 2) & 1u};
              p += dealii::Point<3>(vertex(0, k[0] + o[0]),
                                    vertex(1, k[1] + o[1]),
                                    vertex(2, k[2] + o[2]));
            }
          return p / 8.;
        }

        /** TriaAccessor::measure(), i.e. GridTools::cell_measure(). */
        double
        measure(const std::array<unsigned int, 3> &k)
        {
          for (unsigned int v = 0; v < 8; ++v)
            vertices[v] = dealii::Point<3>(vertex(0, k[0] + (v & 1u)),
                                           vertex(1, k[1] + ((v >> 1) & 1u)),
                                           vertex(2, k[2] + ((v >> 2) & 1u)));
          static const unsigned int indices[8] = {0, 1, 2, 3, 4, 5, 6, 7};
          return dealii::GridTools::cell_measure<3>(
            vertices, dealii::ArrayView<const unsigned int>(indices, 8));
        }

        std::array<unsigned int, 3> n;
        std::array<double, 3>       lower, delta;

      private:
        std::vector<dealii::Point<3>> vertices;
      };

      /** Whether Scene::create_coarse_mesh() removes the cell with centre
       * @p x (its centre lies in a notch). */
      bool
      in_notch(const std::vector<dealii::BoundingBox<3>> &notches,
               const dealii::Point<3>                    &x)
      {
        return std::any_of(notches.begin(),
                           notches.end(),
                           [&](const dealii::BoundingBox<3> &box) {
                             return box.point_inside(x);
                           });
      }
    } // namespace



    CellGeometry
    scene_cells(const Geometry::Scene &scene)
    {
      if (!is_lattice_scene(scene))
        {
          dealii::Triangulation<3> tria;
          scene.create_triangulation(tria);
          return cell_geometry(tria);
        }
      std::vector<std::uint64_t> index;
      return scene_cells(
        scene, [](const dealii::Point<3> &) { return true; }, index);
    }



    CellGeometry
    scene_cells(const Geometry::Scene                               &scene,
                const std::function<bool(const dealii::Point<3> &)> &keep,
                std::vector<std::uint64_t>                          &index)
    {
      CellGeometry cells;
      index.clear();
      if (!is_lattice_scene(scene))
        {
          dealii::Triangulation<3> tria;
          scene.create_triangulation(tria);
          const CellGeometry all = cell_geometry(tria);
          for (std::size_t c = 0; c < all.centre.size(); ++c)
            if (keep(all.centre[c]))
              {
                cells.centre.push_back(all.centre[c]);
                cells.measure.push_back(all.measure[c]);
                cells.zone.push_back(all.zone[c]);
                index.push_back(c);
              }
          return cells;
        }
      Lattice     lattice(scene);
      const auto &notches = scene.get_notches();
      // The index among the cells the notches leave.
      std::uint64_t n_left = 0;
      for (std::size_t c = 0; c < lattice.n_cells(); ++c)
        {
          const auto             k = lattice.index(c);
          const dealii::Point<3> x = lattice.centre(k);
          if (in_notch(notches, x))
            continue;
          if (keep(x))
            {
              cells.centre.push_back(x);
              cells.measure.push_back(lattice.measure(k));
              index.push_back(n_left);
            }
          ++n_left;
        }
      require(n_left > 0,
              "Geometry/Notches",
              "the notches remove every cell of the body");
      cells.zone.assign(cells.centre.size(),
                        static_cast<std::uint8_t>(scene.get_zone()));
      return cells;
    }



    NodeSet
    create_lattice_nodes(
      const Geometry::Scene               &scene,
      const unsigned int                   rank,
      const unsigned int                   n_ranks,
      const std::function<double(double)> &horizon_of_spacing)
    {
      Lattice                lattice(scene);
      const std::size_t      n_cells = lattice.n_cells();
      const auto            &notches = scene.get_notches();
      constexpr unsigned int none    = dealii::numbers::invalid_unsigned_int;

      // Pass 1: which cells the notches remove (as create_coarse_mesh()
      // does, by the cell centre), the lowest kept centre and the smallest
      // volume, which fix the Morton grid and the spacing.
      std::vector<std::size_t> removed;
      dealii::Point<3>         lo(std::numeric_limits<double>::max(),
                          std::numeric_limits<double>::max(),
                          std::numeric_limits<double>::max());
      double                   min_volume = std::numeric_limits<double>::max();
      for (std::size_t c = 0; c < n_cells; ++c)
        {
          const auto             k = lattice.index(c);
          const dealii::Point<3> x = lattice.centre(k);
          if (in_notch(notches, x))
            {
              removed.push_back(c);
              continue;
            }
          min_volume = std::min(min_volume, lattice.measure(k));
          for (unsigned int d = 0; d < 3; ++d)
            lo[d] = std::min(lo[d], x[d]);
        }
      const std::size_t n = n_cells - removed.size();
      require(n > 0,
              "Geometry/Notches",
              "the notches remove every cell of the body");
      require(n < std::numeric_limits<unsigned int>::max(),
              "Geometry/Subdivisions",
              "more than 4e9 nodes");
      const double spacing = std::cbrt(min_volume);
      // Global identity: the index among the kept cells.
      auto global_id = [&](const std::size_t c) {
        return c - (std::lower_bound(removed.begin(), removed.end(), c) -
                    removed.begin());
      };
      auto is_removed = [&](const std::size_t c) {
        return std::binary_search(removed.begin(), removed.end(), c);
      };

      // Pass 2: the Morton positions, (code, cell) sorted; equal codes keep
      // the cell order, as create_nodes()'s sort does.
      std::vector<std::pair<std::uint64_t, std::size_t>> order;
      Base::reserve_on_huge_pages(order, n);
      for (std::size_t c = 0; c < n_cells; ++c)
        {
          if (!removed.empty() && is_removed(c))
            continue;
          const auto             k = lattice.index(c);
          const dealii::Point<3> x = lattice.centre(k);
          std::uint64_t          m[3];
          for (unsigned int d = 0; d < 3; ++d)
            m[d] = lattice_coordinate(x, lo, spacing, d);
          order.emplace_back(morton_code(m[0], m[1], m[2]), c);
        }
      std::sort(order.begin(), order.end());
      std::vector<unsigned int> position_of_cell(n_cells, none);
      for (std::size_t p = 0; p < n; ++p)
        position_of_cell[order[p].second] = p;
      std::vector<std::size_t> cell_of_position;
      Base::assign_on_huge_pages(cell_of_position, n, std::size_t(0));
      for (std::size_t p = 0; p < n; ++p)
        cell_of_position[p] = order[p].second;
      std::vector<std::pair<std::uint64_t, std::size_t>>().swap(order);

      // Owned: a block of positions. Ghosts: cells of other blocks within
      // the horizon of an owned node, through the lattice offsets that can
      // reach that far.
      const unsigned int begin   = block_begin(n, rank, n_ranks);
      const unsigned int end     = block_begin(n, rank + 1, n_ranks);
      const double       horizon = horizon_of_spacing(spacing);
      const double       limit2  = std::pow(horizon * (1 + 1e-10), 2);
      std::array<int, 3> reach;
      for (unsigned int d = 0; d < 3; ++d)
        reach[d] = static_cast<int>(std::ceil(horizon / lattice.delta[d])) + 1;
      // The offsets whose cell centres can lie within the horizon: those
      // of the horizon sphere, with a margin far above the round-off of
      // the centres (the test of each candidate below decides). About a
      // sixth of the box of offsets.
      std::vector<std::array<int, 3>> offsets;
      for (int dz = -reach[2]; dz <= reach[2]; ++dz)
        for (int dy = -reach[1]; dy <= reach[1]; ++dy)
          for (int dx = -reach[0]; dx <= reach[0]; ++dx)
            {
              const double ox = dx * lattice.delta[0],
                           oy = dy * lattice.delta[1],
                           oz = dz * lattice.delta[2];
              if (ox * ox + oy * oy + oz * oz <= limit2 * (1 + 1e-6))
                offsets.push_back({{dx, dy, dz}});
            }
      std::vector<std::uint8_t> ghost(n, 0);
      if (n_ranks > 1)
        for (unsigned int p = begin; p < end; ++p)
          {
            const auto             k = lattice.index(cell_of_position[p]);
            const dealii::Point<3> x = lattice.centre(k);
            for (const auto &[dx, dy, dz] : offsets)
              {
                const long jx = long(k[0]) + dx, jy = long(k[1]) + dy,
                           jz = long(k[2]) + dz;
                if (jx < 0 || jy < 0 || jz < 0 || jx >= lattice.n[0] ||
                    jy >= lattice.n[1] || jz >= lattice.n[2])
                  continue;
                const unsigned int q =
                  position_of_cell[lattice.cell(jx, jy, jz)];
                if (q == none || (q >= begin && q < end) || ghost[q])
                  continue;
                const std::array<unsigned int, 3> kj = {
                  {static_cast<unsigned int>(jx),
                   static_cast<unsigned int>(jy),
                   static_cast<unsigned int>(jz)}};
                if (x.distance_square(lattice.centre(kj)) <= limit2)
                  ghost[q] = 1;
              }
          }

      NodeSet nodes;
      nodes.spacing = spacing;
      // Cubic cells: the Morton index of every centre steps by one cell.
      nodes.lattice = true;
      for (unsigned int d = 0; d < 3; ++d)
        nodes.lattice = nodes.lattice &&
                        std::abs(lattice.delta[d] - spacing) <= 1e-9 * spacing;
      nodes.lattice_origin = lo;
      nodes.n_global       = n;
      nodes.n_owned        = end - begin;
      for (unsigned int p = begin; p < end; ++p)
        nodes.owned_position.push_back(p);
      for (unsigned int p = 0; p < n; ++p)
        if (ghost[p])
          nodes.ghost_position.push_back(p);
      nodes.n_ghost              = nodes.ghost_position.size();
      const unsigned int n_local = nodes.n_local();
      Base::resize_on_huge_pages(nodes.reference_position, n_local);
      Base::resize_on_huge_pages(nodes.volume, n_local);
      Base::resize_on_huge_pages(nodes.global_id, n_local);
      nodes.zone.assign(n_local, static_cast<std::uint8_t>(scene.get_zone()));
      for (unsigned int l = 0; l < n_local; ++l)
        {
          const std::size_t c         = cell_of_position[nodes.position(l)];
          const auto        k         = lattice.index(c);
          nodes.reference_position[l] = lattice.centre(k);
          nodes.volume[l]             = lattice.measure(k);
          nodes.global_id[l]          = global_id(c);
        }
      if (n_ranks > 1)
        {
          nodes.owner.resize(n);
          for (unsigned int r = 0; r < n_ranks; ++r)
            std::fill(nodes.owner.begin() + block_begin(n, r, n_ranks),
                      nodes.owner.begin() + block_begin(n, r + 1, n_ranks),
                      r);
        }
      return nodes;
    }
  } // namespace PD
} // namespace perideal
