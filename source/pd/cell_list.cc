#include <perideal/pd/cell_list.h>

#include <algorithm>
#include <cmath>

namespace perideal
{
  namespace PD
  {
    CellList::CellList(const std::vector<dealii::Point<3>> &points,
                       const unsigned int                   n_points,
                       const double                         bin_size)
      : bin_size(bin_size)
    {
      lower                  = n_points == 0 ? dealii::Point<3>() : points[0];
      dealii::Point<3> upper = lower;
      for (unsigned int i = 0; i < n_points; ++i)
        for (unsigned int d = 0; d < 3; ++d)
          {
            lower[d] = std::min(lower[d], points[i][d]);
            upper[d] = std::max(upper[d], points[i][d]);
          }
      for (unsigned int d = 0; d < 3; ++d)
        n_bins[d] = std::max(
          1L,
          static_cast<long>(std::floor((upper[d] - lower[d]) / bin_size)) + 1);
      const std::size_t total_bins = n_bins[0] * n_bins[1] * n_bins[2];
      bin_start.assign(total_bins + 1, 0);
      std::vector<unsigned int> point_bin(n_points);
      for (unsigned int i = 0; i < n_points; ++i)
        {
          point_bin[i] = bin(coordinate(points[i], 0),
                             coordinate(points[i], 1),
                             coordinate(points[i], 2));
          ++bin_start[point_bin[i] + 1];
        }
      for (std::size_t b = 0; b < total_bins; ++b)
        bin_start[b + 1] += bin_start[b];
      bin_points.resize(n_points);
      std::vector<unsigned int> fill(bin_start.begin(), bin_start.end() - 1);
      for (unsigned int i = 0; i < n_points; ++i)
        bin_points[fill[point_bin[i]]++] = i;
    }



    std::size_t
    CellList::gather(const std::vector<dealii::Point<3>> &X,
                     const unsigned int                   i,
                     const double                         limit2,
                     std::vector<std::uint64_t>          &found) const
    {
      const long bx = coordinate(X[i], 0), by = coordinate(X[i], 1),
                 bz = coordinate(X[i], 2);
      const long x0 = std::max(0L, bx - 2),
                 x1 = std::min(n_bins[0] - 1, bx + 2);
      const long y0 = std::max(0L, by - 2),
                 y1 = std::min(n_bins[1] - 1, by + 2);
      const long z0 = std::max(0L, bz - 2),
                 z1 = std::min(n_bins[2] - 1, bz + 2);
      // Room for every candidate first: with no reallocation in the loops
      // below, their counters and sums stay in registers.
      std::size_t n_candidates = 0;
      for (long z = z0; z <= z1; ++z)
        for (long y = y0; y <= y1; ++y)
          n_candidates +=
            bin_start[bin(x1, y, z) + 1] - bin_start[bin(x0, y, z)];
      if (found.size() < n_candidates)
        found.resize(n_candidates);
      std::uint64_t *const out     = found.data();
      std::size_t          n_found = 0;
      const double         x = X[i][0], y = X[i][1], z = X[i][2];
      for (long bin_z = z0; bin_z <= z1; ++bin_z)
        for (long bin_y = y0; bin_y <= y1; ++bin_y)
          {
            const std::size_t last = bin_start[bin(x1, bin_y, bin_z) + 1];
            // No call in this loop: its counters stay in registers. The sum
            // is that of Point::distance_square().
            for (std::size_t k = bin_start[bin(x0, bin_y, bin_z)]; k < last;
                 ++k)
              {
                const unsigned int j  = bin_points[k];
                const double       d0 = x - X[j][0], d1 = y - X[j][1],
                             d2 = z - X[j][2];
                if (j != i && d0 * d0 + d1 * d1 + d2 * d2 <= limit2)
                  out[n_found++] = j;
              }
          }
      return n_found;
    }
  } // namespace PD
} // namespace perideal
