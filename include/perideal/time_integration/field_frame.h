#ifndef perideal_time_integration_field_frame_h
#define perideal_time_integration_field_frame_h

#include <perideal/base/huge_pages.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/parallel.h>
#include <deal.II/base/point.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace perideal
{
  namespace TimeIntegration
  {
    /**
     * Where the fields of a region live on this process: a cloud of nodes
     * (peridynamics: one vertex cell per point) or hexahedra between the
     * points (finite elements: 8 point indices per cell, in VTK order).
     */
    struct FieldGeometry
    {
      std::vector<dealii::Point<3>> points;
      /** Empty for a cloud; else nodes_per_cell point indices per cell. */
      std::vector<std::uint32_t> connectivity;
      unsigned int               nodes_per_cell = 1;

      std::uint64_t
      n_cells() const
      {
        return nodes_per_cell == 1 ? points.size() :
                                     connectivity.size() / nodes_per_cell;
      }
    };

    /** One field of a frame: its name, its first column (see
     * FieldFrame::names) and its components: 1 (a scalar), 3 (a vector)
     * or 6 (a symmetric tensor, in the order of tensor_entries). */
    struct FieldArray
    {
      std::string  name;
      unsigned int first_column = 0;
      unsigned int n_components = 1;
    };

    /** The entries (row, column) of a frame's symmetric tensor, in XDMF's
     * Tensor6 order: xx, xy, xz, yy, yz, zz. */
    constexpr unsigned int tensor_entries[6][2] =
      {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
    /** The column names' endings of the components of a symmetric tensor,
     * in the order of tensor_entries. */
    constexpr const char *tensor_suffixes[6] =
      {"_xx", "_xy", "_xz", "_yy", "_yz", "_zz"};

    /**
     * The fields of a region at one output time on its geometry (shared:
     * a mesh's points and cells are made once for all frames; a geometry
     * is not changed once it is in a frame, so that writers may tell an
     * unchanged one by its address).
     *
     * The values are held as they are written, Float32, field by field:
     * the writers pass each field's block to the files as it is. No
     * double-precision copy is staged (it took 8 bytes per column and
     * point, 3 MB for 16,900 nodes, whose first touch cost up to 6 ms).
     */
    struct FieldFrame
    {
      std::shared_ptr<const FieldGeometry> geometry;
      /** One name per column. Names ending in _x, _y, _z in a row are the
       * components of one vector field; names ending in the
       * tensor_suffixes in a row those of one symmetric tensor. */
      std::vector<std::string> names;
      /** The fields the names make (set by set_columns()). */
      std::vector<FieldArray> arrays;
      /** Field by field, each n_points() x n_components, point by point
       * (on huge pages: a frame is written in full at once). */
      Base::HugePageVector<float> values;

      /**
       * Name the columns and size the values for @p n_points points (the
       * geometry's). The values keep their storage from frame to frame;
       * every entry is to be set by the caller.
       */
      void
      set_columns(const std::vector<std::string> &column_names,
                  std::size_t                     n_points);

      /** The points of the frame. */
      std::size_t
      n_points() const
      {
        return n;
      }

      /** The most columns a frame has. */
      static constexpr unsigned int max_columns = 32;

      /**
       * Set every value: @p fill(i, row) writes the columns of point i,
       * as doubles, to row[0 .. names.size()). On the threads, block by
       * block of points: a block's rows stay in cache while they go to
       * the fields one after the other (point by point, every field's
       * array would be written at once: about twice as slow here).
       */
      template <typename RowFunction>
      void
      fill_rows(const RowFunction &fill);

      /** Column @p c at point @p i. */
      float
      at(const std::size_t i, const unsigned int c) const
      {
        return values[column_start[c] + i * column_stride[c]];
      }

    private:
      std::size_t               n = 0;
      std::vector<std::size_t>  column_start;
      std::vector<unsigned int> column_stride;
    };



    template <typename RowFunction>
    void
    FieldFrame::fill_rows(const RowFunction &fill)
    {
      constexpr std::size_t block     = 128;
      const unsigned int    n_columns = names.size();
      dealii::parallel::apply_to_subranges(
        std::size_t(0),
        (n + block - 1) / block,
        [&](const std::size_t first_block, const std::size_t end_block) {
          std::array<double, block * max_columns> rows;
          for (std::size_t k = first_block; k < end_block; ++k)
            {
              const std::size_t begin = k * block;
              const std::size_t end   = std::min(n, begin + block);
              for (std::size_t i = begin; i < end; ++i)
                fill(i, &rows[(i - begin) * n_columns]);
              for (const FieldArray &a : arrays)
                {
                  const unsigned int m  = a.n_components;
                  float *const       to = values.data() + n * a.first_column;
                  for (std::size_t i = begin; i < end; ++i)
                    for (unsigned int j = 0; j < m; ++j)
                      to[i * m + j] = static_cast<float>(
                        rows[(i - begin) * n_columns + a.first_column + j]);
                }
            }
        },
        4);
    }
  } // namespace TimeIntegration
} // namespace perideal

#endif
