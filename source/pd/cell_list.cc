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
  } // namespace PD
} // namespace perideal
