#ifndef perideal_io_point_output_h
#define perideal_io_point_output_h

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/point.h>

#include <string>
#include <utility>
#include <vector>

namespace perideal
{
  namespace IO
  {
    /**
     * Field output of a cloud of points (the peridynamic nodes) through
     * deal.II's DataOutBase with zero-dimensional patches: VTU files with a
     * PVD series, and HDF5 files with an XDMF series, both for ParaView.
     * Each file is written under a temporary name and renamed; the series
     * files are rewritten after each output step.
     */
    class PointOutput : public dealii::DataOutInterface<0, 3>
    {
    public:
      /** Files go to @p directory and are named @p base_name-NNNNN.*. */
      PointOutput(const std::string &directory,
                  const std::string &base_name,
                  const bool         vtu,
                  const bool         hdf5);

      /**
       * Start a new frame with the node positions (reference or current,
       * as the caller chooses) and the names of the data components. Names
       * that end in _x, _y, _z in a row are written as vectors.
       */
      void
      begin_frame(const std::vector<dealii::Point<3>> &points,
                  const std::vector<std::string>      &component_names);

      /** Set component @p c of point @p i. */
      void
      set(const unsigned int i, const unsigned int c, const double value)
      {
        patches[i].data(c, 0) = static_cast<float>(value);
      }

      /** Write the frame at @p time and update the series files. */
      void
      write_frame(const double time);

    private:
      const std::vector<dealii::DataOutBase::Patch<0, 3>> &
      get_patches() const override
      {
        return patches;
      }
      std::vector<std::string>
      get_dataset_names() const override
      {
        return names;
      }
      std::vector<std::tuple<
        unsigned int,
        unsigned int,
        std::string,
        dealii::DataComponentInterpretation::DataComponentInterpretation>>
      get_nonscalar_data_ranges() const override;

      std::string                                   directory, base_name;
      bool                                          vtu, hdf5;
      unsigned int                                  frame = 0;
      std::vector<dealii::DataOutBase::Patch<0, 3>> patches;
      std::vector<std::string>                      names;
      std::vector<std::pair<double, std::string>>   vtu_series;
      std::vector<dealii::XDMFEntry>                xdmf_series;
    };
  } // namespace IO
} // namespace perideal

#endif
