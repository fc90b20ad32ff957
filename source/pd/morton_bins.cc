#include <perideal/pd/morton_bins.h>

#include <algorithm>
#include <cmath>

namespace perideal
{
  namespace PD
  {
    MortonBins::MortonBins(const NodeSet &nodes, const double horizon)
      : nodes(nodes)
    {
      const unsigned int n_local = nodes.n_local();
      const auto        &X       = nodes.reference_position;
      // The lattice index the node positions were ordered by.
      index.resize(n_local);
      for (unsigned int l = 0; l < n_local; ++l)
        for (unsigned int d = 0; d < 3; ++d)
          index[l][d] = static_cast<std::uint32_t>(
            lattice_coordinate(X[l], nodes.lattice_origin, nodes.spacing, d));
      // A neighbour within the horizon is at most this many cells away
      // along each direction (a margin far above the centres' round-off).
      reach = static_cast<std::uint32_t>(
        std::floor(horizon * (1 + 1e-10) / nodes.spacing + 1e-6));
      reach_squared =
        std::pow(horizon * (1 + 1e-10) / nodes.spacing, 2) * (1 + 1e-6);

      std::array<std::uint32_t, 3> last_bin = {{0, 0, 0}};
      first_bin                             = {{~0u, ~0u, ~0u}};
      for (const auto &k : index)
        for (unsigned int d = 0; d < 3; ++d)
          {
            first_bin[d] = std::min(first_bin[d], k[d] >> 1);
            last_bin[d]  = std::max(last_bin[d], k[d] >> 1);
          }
      for (unsigned int d = 0; d < 3; ++d)
        n_bins[d] = n_local == 0 ? 0 : last_bin[d] - first_bin[d] + 1;
      bin_start.assign(std::size_t(n_bins[0]) * n_bins[1] * n_bins[2] + 1, 0);
      auto bin_of_node = [&](const unsigned int l) {
        return bin_of({{index[l][0] >> 1, index[l][1] >> 1, index[l][2] >> 1}});
      };
      for (unsigned int l = 0; l < n_local; ++l)
        ++bin_start[bin_of_node(l) + 1];
      for (std::size_t b = 0; b + 1 < bin_start.size(); ++b)
        bin_start[b + 1] += bin_start[b];
      // Each bin's nodes in position order: the owned nodes and the ghosts
      // (each ascending in position) merged.
      bin_nodes.resize(n_local);
      std::vector<unsigned int> fill(bin_start.begin(), bin_start.end() - 1);
      unsigned int              o = 0, g = nodes.n_owned;
      while (o < nodes.n_owned || g < n_local)
        {
          const bool owned =
            g == n_local ||
            (o < nodes.n_owned && nodes.position(o) < nodes.position(g));
          const unsigned int l              = owned ? o++ : g++;
          bin_nodes[fill[bin_of_node(l)]++] = l;
        }
    }



    std::size_t
    MortonBins::max_candidates() const
    {
      const std::size_t per_direction = reach + 2;
      return 8 * per_direction * per_direction * per_direction;
    }



    namespace
    {
      /** The squared gap, in lattice cells, between the cells @p k and
       * @p b along three directions: 0 where they overlap. */
      inline std::uint64_t
      gap_squared(const std::array<std::uint32_t, 3> &k_low,
                  const std::array<std::uint32_t, 3> &k_high,
                  const std::array<std::uint32_t, 3> &bin)
      {
        std::uint64_t sum = 0;
        for (unsigned int d = 0; d < 3; ++d)
          {
            const std::uint32_t low = 2 * bin[d], high = low + 1;
            const std::uint64_t gap = low > k_high[d] ? low - k_high[d] :
                                      k_low[d] > high ? k_low[d] - high :
                                                        0;
            sum += gap * gap;
          }
        return sum;
      }
    } // namespace



    std::size_t
    MortonBins::gather(const unsigned int   i,
                       const double         limit2,
                       std::uint64_t *const found)
    {
      const std::array<std::uint32_t, 3> &k = index[i];
      // The bins that any cell of i's bin can reach, in the order of their
      // codes, once per bin: bins whose cells all lie farther than the
      // horizon (in whole cells, with a margin far above the round-off)
      // are left out.
      const std::array<std::uint32_t, 3> own = {
        {k[0] >> 1, k[1] >> 1, k[2] >> 1}};
      const std::size_t own_bin = bin_of(own);
      if (own_bin != window_of)
        {
          window_of = own_bin;
          window.clear();
          window_bins.clear();
          const std::array<std::uint32_t, 3>
            low  = {{2 * own[0], 2 * own[1], 2 * own[2]}},
            high = {{low[0] + 1, low[1] + 1, low[2] + 1}};
          std::array<std::uint32_t, 3> from, to;
          for (unsigned int d = 0; d < 3; ++d)
            {
              from[d] = std::max(first_bin[d],
                                 (low[d] > reach ? low[d] - reach : 0) >> 1);
              to[d] =
                std::min(first_bin[d] + n_bins[d] - 1, (high[d] + reach) >> 1);
            }
          for (std::uint32_t z = from[2]; z <= to[2]; ++z)
            for (std::uint32_t y = from[1]; y <= to[1]; ++y)
              for (std::uint32_t x = from[0]; x <= to[0]; ++x)
                {
                  const std::array<std::uint32_t, 3> at = {{x, y, z}};
                  const std::size_t                  b  = bin_of(at);
                  if (bin_start[b] == bin_start[b + 1] ||
                      double(gap_squared(low, high, at)) > reach_squared)
                    continue;
                  window.emplace_back(morton_code(x, y, z), window_bins.size());
                  window_bins.push_back({b, at});
                }
          std::sort(window.begin(), window.end());
        }

      const auto  &X = nodes.reference_position;
      const double x = X[i][0], y = X[i][1], z = X[i][2];
      std::size_t  n_found = 0;
      for (const auto &[code, entry] : window)
        {
          const WindowBin &w = window_bins[entry];
          if (double(gap_squared(k, k, w.at)) > reach_squared)
            continue;
          for (unsigned int e = bin_start[w.bin]; e < bin_start[w.bin + 1]; ++e)
            {
              const unsigned int j = bin_nodes[e];
              const double d0 = x - X[j][0], d1 = y - X[j][1], d2 = z - X[j][2];
              if (j != i && d0 * d0 + d1 * d1 + d2 * d2 <= limit2)
                found[n_found++] = j;
            }
        }
      return n_found;
    }
  } // namespace PD
} // namespace perideal
