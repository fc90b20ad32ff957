#include <perideal/io/point_output.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace perideal
{
  namespace IO
  {
    namespace
    {
      void
      rename_or_throw(const std::string &from, const std::string &to)
      {
        if (std::rename(from.c_str(), to.c_str()) != 0)
          throw std::runtime_error("cannot rename '" + from + "' to '" + to +
                                   "'");
      }
    } // namespace



    PointOutput::PointOutput(const std::string &directory,
                             const std::string &base_name,
                             const bool         vtu,
                             const bool         hdf5)
      : directory(directory)
      , base_name(base_name)
      , vtu(vtu)
      , hdf5(hdf5)
    {}



    void
    PointOutput::begin_frame(const std::vector<dealii::Point<3>> &points,
                             const std::vector<std::string> &component_names)
    {
      names = component_names;
      patches.resize(points.size());
      for (unsigned int i = 0; i < points.size(); ++i)
        {
          patches[i].vertices[0]          = points[i];
          patches[i].patch_index          = i;
          patches[i].points_are_available = false;
          patches[i].data.reinit(names.size(), 1);
        }
    }



    std::vector<std::tuple<
      unsigned int,
      unsigned int,
      std::string,
      dealii::DataComponentInterpretation::DataComponentInterpretation>>
    PointOutput::get_nonscalar_data_ranges() const
    {
      std::vector<std::tuple<
        unsigned int,
        unsigned int,
        std::string,
        dealii::DataComponentInterpretation::DataComponentInterpretation>>
        ranges;
      for (unsigned int c = 0; c + 2 < names.size(); ++c)
        {
          const std::string &n = names[c];
          if (n.size() > 2 && n.substr(n.size() - 2) == "_x" &&
              names[c + 1] == n.substr(0, n.size() - 2) + "_y" &&
              names[c + 2] == n.substr(0, n.size() - 2) + "_z")
            {
              ranges.emplace_back(c,
                                  c + 2,
                                  n.substr(0, n.size() - 2),
                                  dealii::DataComponentInterpretation::
                                    component_is_part_of_vector);
              c += 2;
            }
        }
      return ranges;
    }



    void
    PointOutput::write_frame(const double time)
    {
      const std::string stem =
        base_name + "-" + dealii::Utilities::int_to_string(frame, 5);
      if (vtu)
        {
          const std::string name = stem + ".vtu";
          {
            std::ofstream out(directory + "/" + name + ".tmp");
            write_vtu(out);
          }
          rename_or_throw(directory + "/" + name + ".tmp",
                          directory + "/" + name);
          vtu_series.emplace_back(time, name);
          {
            std::ofstream out(directory + "/" + base_name + ".pvd.tmp");
            dealii::DataOutBase::write_pvd_record(out, vtu_series);
          }
          rename_or_throw(directory + "/" + base_name + ".pvd.tmp",
                          directory + "/" + base_name + ".pvd");
        }
      if (hdf5)
        {
          const std::string                  name = stem + ".h5";
          dealii::DataOutBase::DataOutFilter filter(
            dealii::DataOutBase::DataOutFilterFlags(false, false));
          write_filtered_data(filter);
          write_hdf5_parallel(filter,
                              directory + "/" + name + ".tmp",
                              MPI_COMM_SELF);
          rename_or_throw(directory + "/" + name + ".tmp",
                          directory + "/" + name);
          xdmf_series.push_back(
            create_xdmf_entry(filter, name, time, MPI_COMM_SELF));
          write_xdmf_file(xdmf_series,
                          directory + "/" + base_name + ".xdmf.tmp",
                          MPI_COMM_SELF);
          rename_or_throw(directory + "/" + base_name + ".xdmf.tmp",
                          directory + "/" + base_name + ".xdmf");
        }
      ++frame;
    }
  } // namespace IO
} // namespace perideal
