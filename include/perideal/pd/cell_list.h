#ifndef perideal_pd_cell_list_h
#define perideal_pd_cell_list_h

#include <deal.II/base/point.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * A cell list: cubic bins of one size over the bounding box of a set of
     * points, the points counting-sorted by bin. With bins of half the
     * search radius, every point within the radius of a point lies in the
     * 5 x 5 x 5 bins around its own (125 bins of half a horizon hold fewer
     * candidates than 27 of a whole one). The family search and the ghost
     * search share it, so that both take their candidates from the same
     * bins.
     */
    class CellList
    {
    public:
      /** Bin the first @p n_points of @p points. */
      CellList(const std::vector<dealii::Point<3>> &points,
               unsigned int                         n_points,
               double                               bin_size);

      /** Bin coordinate of @p p along @p d (clamped to the box). */
      long
      coordinate(const dealii::Point<3> &p, const unsigned int d) const
      {
        const long k =
          static_cast<long>(std::floor((p[d] - lower[d]) / bin_size));
        return k < n_bins[d] - 1 ? k : n_bins[d] - 1;
      }

      /** Bin of the bin coordinates (x fastest). */
      std::size_t
      bin(const long x, const long y, const long z) const
      {
        return x + n_bins[0] * (y + n_bins[1] * z);
      }

      /**
       * Write the binned points j != i within the radius of point @p i of
       * @p points (squared distance at most @p limit2, the sum of
       * Point::distance_square()) to @p found, bin by bin, growing it as
       * needed; return their number. With bins of half the radius, the
       * 5 x 5 x 5 bins around i's hold them all.
       */
      std::size_t
      gather(const std::vector<dealii::Point<3>> &points,
             unsigned int                         i,
             double                               limit2,
             std::vector<std::uint64_t>          &found) const;

      std::size_t
      n_total_bins() const
      {
        return bin_start.size() - 1;
      }

      std::array<long, 3> n_bins;
      /** The points of bin b: bin_points[bin_start[b] ... bin_start[b+1]). */
      std::vector<unsigned int> bin_start;
      std::vector<unsigned int> bin_points;

    private:
      dealii::Point<3> lower;
      double           bin_size;
    };
  } // namespace PD
} // namespace perideal

#endif
