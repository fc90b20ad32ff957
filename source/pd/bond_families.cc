#include <perideal/base/huge_pages.h>
#include <perideal/pd/bond_families.h>
#include <perideal/pd/cell_list.h>
#include <perideal/pd/morton_bins.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

namespace perideal
{
  namespace PD
  {
    bool
    segment_crosses_box(const dealii::Point<3>       &a,
                        const dealii::Point<3>       &b,
                        const dealii::BoundingBox<3> &box)
    {
      // Parameter interval [t0, t1] of a + t (b - a) inside each slab
      // lo < x_d < hi; the segment crosses the open box if the intersection
      // of the three intervals and [0, 1] has a positive length.
      const auto &[lo, hi] = box.get_boundary_points();
      const double tolerance =
        1e-12 * std::max(box.side_length(0),
                         std::max(box.side_length(1), box.side_length(2)));
      double t0 = 0, t1 = 1;
      for (unsigned int d = 0; d < 3; ++d)
        {
          const double from = a[d], step = b[d] - a[d];
          if (std::abs(step) <= tolerance)
            {
              if (from <= lo[d] + tolerance || from >= hi[d] - tolerance)
                return false;
              continue;
            }
          double s0 = (lo[d] - from) / step, s1 = (hi[d] - from) / step;
          if (s0 > s1)
            std::swap(s0, s1);
          t0 = std::max(t0, s0);
          t1 = std::min(t1, s1);
        }
      return t1 - t0 > 1e-12;
    }



    namespace
    {
      /**
       * Sort @p keys (position << 32 | index, positions unique) by
       * position: least significant digit first, over the offsets from
       * the family's lowest position. A family's sort by comparisons cost
       * about 18 ns per bond, mostly mispredicted branches; this has none.
       */
      void
      sort_by_position(std::uint64_t *const        keys,
                       const std::size_t           n,
                       std::vector<std::uint64_t> &buffer)
      {
        if (n < 32)
          {
            std::sort(keys, keys + n);
            return;
          }
        // Digits of the offset from the lowest position, as few passes of
        // at most 8 bits as its range needs, each of equal width: a
        // family of a million-node lattice spans about 21 bits, three
        // passes of 7 bits, whose counts need half the buckets of 8.
        std::uint32_t lowest = ~0u, highest = 0;
        for (std::size_t k = 0; k < n; ++k)
          {
            const auto p = static_cast<std::uint32_t>(keys[k] >> 32);
            lowest       = std::min(lowest, p);
            highest      = std::max(highest, p);
          }
        const std::uint32_t range = highest - lowest;
        if (range == 0)
          return;
        const unsigned int  bits     = 32 - __builtin_clz(range);
        const unsigned int  n_passes = (bits + 7) / 8;
        const unsigned int  width    = (bits + n_passes - 1) / n_passes;
        const std::uint32_t mask     = (1u << width) - 1;
        const unsigned int  n_digits = 1u << width;
        buffer.resize(n);
        std::uint64_t *from = keys, *to = buffer.data();
        auto           digit = [lowest, mask](const std::uint64_t key,
                                    const unsigned int  shift) {
          return ((static_cast<std::uint32_t>(key >> 32) - lowest) >> shift) &
                 mask;
        };
        for (unsigned int pass = 0; pass < n_passes; ++pass)
          {
            const unsigned int            shift = pass * width;
            std::array<unsigned int, 257> start;
            std::fill(start.begin(), start.begin() + n_digits + 1, 0u);
            for (std::size_t k = 0; k < n; ++k)
              ++start[digit(from[k], shift) + 1];
            for (unsigned int d = 0; d < n_digits; ++d)
              start[d + 1] += start[d];
            for (std::size_t k = 0; k < n; ++k)
              to[start[digit(from[k], shift)]++] = from[k];
            std::swap(from, to);
          }
        if (from != keys)
          std::copy(from, from + n, keys);
      }
    } // namespace



    BondFamilies
    find_bond_families(const NodeSet                             &nodes,
                       const double                               horizon,
                       const InfluenceFunction                   &influence,
                       const std::vector<dealii::BoundingBox<3>> &voids)
    {
      const unsigned int n_local = nodes.n_local();
      const auto        &X       = nodes.reference_position;

      BondFamilies bonds;
      bonds.per_bond_weights = !influence.is_constant();
      bonds.offset.resize(nodes.n_owned + 1, 0);
      bonds.family_volume.resize(nodes.n_owned);
      const double limit2 = std::pow(horizon * (1 + 1e-10), 2);
      // Capacity for a full family everywhere (the volume of the horizon
      // sphere in nodes, plus a margin): pages that are never written cost
      // no memory, and the arrays are not copied while they grow.
      const double per_node =
        4. / 3. * M_PI * std::pow(horizon / std::max(nodes.spacing, 1e-300), 3);
      if (nodes.spacing > 0 && per_node < 1e4)
        {
          const std::size_t capacity =
            static_cast<std::size_t>(1.1 * per_node + 8) * nodes.n_owned;
          Base::reserve_on_huge_pages(bonds.neighbor, capacity);
          if (bonds.per_bond_weights)
            Base::reserve_on_huge_pages(bonds.weight, capacity);
        }
      // On a cubic lattice the families come in position order from bins
      // aligned to the Morton code; otherwise from a cell list of bins of
      // half a horizon, sorted.
      std::optional<MortonBins> morton_bins;
      std::optional<CellList>   cells;
      if (nodes.lattice)
        morton_bins.emplace(nodes, horizon);
      else
        cells.emplace(X, n_local, 0.5 * horizon);
      std::vector<std::uint64_t>                  family, sort_buffer;
      std::vector<const dealii::BoundingBox<3> *> near_voids;
      if (morton_bins)
        family.resize(morton_bins->max_candidates());
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          // Only a void within a horizon of i can cut one of its bonds.
          near_voids.clear();
          for (const auto &v : voids)
            {
              const auto &[vlo, vhi] = v.get_boundary_points();
              double d2              = 0;
              for (unsigned int d = 0; d < 3; ++d)
                {
                  const double out =
                    std::max({vlo[d] - X[i][d], 0., X[i][d] - vhi[d]});
                  d2 += out * out;
                }
              if (d2 <= 1.01 * limit2)
                near_voids.push_back(&v);
            }
          // Every candidate of i: from the Morton bins in position order,
          // or from the cell list, to be sorted below.
          std::size_t n_found =
            morton_bins ? morton_bins->gather(i, limit2, family.data()) :
                          cells->gather(X, i, limit2, family);
          std::uint64_t *const found = family.data();
          // The bonds that a void cuts are not bonds.
          if (!near_voids.empty())
            n_found = std::remove_if(
                        found,
                        found + n_found,
                        [&](const std::uint64_t j) {
                          return std::any_of(
                            near_voids.begin(),
                            near_voids.end(),
                            [&](const dealii::BoundingBox<3> *v) {
                              // From the end of lower position: the
                              // same bits for i->j and j->i, so
                              // families are symmetric.
                              return nodes.position(i) < nodes.position(j) ?
                                       segment_crosses_box(X[i], X[j], *v) :
                                       segment_crosses_box(X[j], X[i], *v);
                            });
                        }) -
                      found;
          // Families in Morton order of the neighbours, independent of the
          // partition: sums over a family add in the same order on any
          // number of processes. Sorted as (position << 32 | neighbour):
          // the sort needs only the positions, which are unique.
          if (!morton_bins)
            {
              for (std::size_t b = 0; b < n_found; ++b)
                found[b] |= std::uint64_t(nodes.position(found[b])) << 32;
              sort_by_position(found, n_found, sort_buffer);
            }
          const std::size_t first_bond = bonds.neighbor.size();
          bonds.neighbor.resize(first_bond + n_found);
          unsigned int *const neighbor = bonds.neighbor.data() + first_bond;
          double              sum      = 0;
          if (bonds.per_bond_weights)
            for (std::size_t b = 0; b < n_found; ++b)
              {
                const unsigned int j = found[b] & 0xffffffffu;
                neighbor[b]          = j;
                const double wv =
                  influence(X[i].distance(X[j])) * nodes.volume[j];
                bonds.weight.push_back(wv);
                sum += wv;
              }
          else
            for (std::size_t b = 0; b < n_found; ++b)
              {
                const unsigned int j = found[b] & 0xffffffffu;
                neighbor[b]          = j;
                sum += nodes.volume[j];
              }
          bonds.family_volume[i] = sum;
          bonds.offset[i + 1]    = bonds.neighbor.size();
        }
      Base::assign_on_huge_pages(bonds.intact, bonds.n_bonds(), 1);
      return bonds;
    }
  } // namespace PD
} // namespace perideal
