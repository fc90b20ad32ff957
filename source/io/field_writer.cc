#include <perideal/io/csv_file.h>
#include <perideal/io/field_writer.h>

#include <deal.II/base/utilities.h>

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace perideal
{
  namespace IO
  {
    namespace
    {
      /**
       * A cloud of points with named values as zero-dimensional patches of
       * DataOutBase. Names that end in _x, _y, _z in a row are written as
       * vectors.
       */
      class PointCloud : public dealii::DataOutInterface<0, 3>
      {
      public:
        PointCloud(const std::vector<dealii::Point<3>> &points,
                   const std::vector<std::string>      &names,
                   const std::vector<double>           &values)
          : names(names)
        {
          const unsigned int n = names.size();
          patches.resize(points.size());
          for (unsigned int i = 0; i < points.size(); ++i)
            {
              patches[i].vertices[0]          = points[i];
              patches[i].patch_index          = i;
              patches[i].points_are_available = false;
              patches[i].data.reinit(n, 1);
              for (unsigned int c = 0; c < n; ++c)
                patches[i].data(c, 0) = static_cast<float>(values[i * n + c]);
            }
        }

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
        get_nonscalar_data_ranges() const override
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

        std::vector<dealii::DataOutBase::Patch<0, 3>> patches;
        std::vector<std::string>                      names;
      };

      /** The points and values of every process on rank 0, in rank order
       * (collective). */
      void
      gather_cloud(const TimeIntegration::FieldFrame &frame,
                   const MPI_Comm                     comm,
                   std::vector<dealii::Point<3>>     &points,
                   std::vector<double>               &values)
      {
        const unsigned int  n_values = frame.names.size() + 3;
        std::vector<double> local(frame.points.size() * n_values);
        for (unsigned int i = 0; i < frame.points.size(); ++i)
          {
            for (unsigned int d = 0; d < 3; ++d)
              local[i * n_values + d] = frame.points[i][d];
            for (unsigned int c = 3; c < n_values; ++c)
              local[i * n_values + c] =
                frame.values[i * frame.names.size() + c - 3];
          }
        const std::vector<int> counts =
          dealii::Utilities::MPI::all_gather(comm,
                                             static_cast<int>(local.size()));
        std::vector<int> offsets(counts.size(), 0);
        for (unsigned int r = 1; r < counts.size(); ++r)
          offsets[r] = offsets[r - 1] + counts[r - 1];
        const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
        std::vector<double> all(root ? offsets.back() + counts.back() : 0);
        const int           ierr = MPI_Gatherv(local.data(),
                                     local.size(),
                                     MPI_DOUBLE,
                                     all.data(),
                                     counts.data(),
                                     offsets.data(),
                                     MPI_DOUBLE,
                                     0,
                                     comm);
        AssertThrowMPI(ierr);
        const unsigned int n_points = all.size() / n_values;
        points.resize(n_points);
        values.resize(n_points * frame.names.size());
        for (unsigned int i = 0; i < n_points; ++i)
          {
            points[i] = dealii::Point<3>(all[i * n_values],
                                         all[i * n_values + 1],
                                         all[i * n_values + 2]);
            for (unsigned int c = 3; c < n_values; ++c)
              values[i * frame.names.size() + c - 3] = all[i * n_values + c];
          }
      }
    } // namespace



    FieldWriter::FieldWriter(const std::string &directory,
                             const std::string &base_name,
                             const bool         vtu,
                             const bool         hdf5,
                             const MPI_Comm     comm)
      : directory(directory)
      , base_name(base_name)
      , vtu(vtu)
      , hdf5(hdf5)
      , comm(comm)
    {}



    void
    FieldWriter::write(const TimeIntegration::FieldFrame &frame,
                       const double                       time)
    {
      if (!vtu && !hdf5)
        return;
      // zlib's fastest level: the files are a third larger than with its
      // best, and written several times faster.
      dealii::DataOutBase::VtkFlags flags;
      flags.compression_level = dealii::DataOutBase::VtkFlags::best_speed;
      if (frame.mesh)
        {
          frame.mesh->set_flags(flags);
          write_frame(*frame.mesh, time, comm, true);
        }
      else
        {
          std::vector<dealii::Point<3>> points;
          std::vector<double>           values;
          gather_cloud(frame, comm, points, values);
          if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
            {
              PointCloud cloud(points, frame.names, values);
              cloud.set_flags(flags);
              write_frame(cloud, time, MPI_COMM_SELF, false);
            }
        }
      ++n_frames;
    }



    template <int dim>
    void
    FieldWriter::write_frame(const dealii::DataOutInterface<dim, 3> &data,
                             const double                            time,
                             const MPI_Comm                          comm,
                             const bool merge_vertices)
    {
      const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
      const std::string stem =
        base_name + "-" + dealii::Utilities::int_to_string(n_frames, 5);
      // Written collectively under a temporary name, renamed by rank 0
      // once every process has finished.
      auto publish = [&](const std::string &name) {
        const int ierr = MPI_Barrier(comm);
        AssertThrowMPI(ierr);
        if (root && std::rename((directory + "/" + name + ".tmp").c_str(),
                                (directory + "/" + name).c_str()) != 0)
          throw std::runtime_error("cannot rename '" + directory + "/" + name +
                                   ".tmp'");
      };
      if (vtu)
        {
          const std::string name = stem + ".vtu";
          data.write_vtu_in_parallel(directory + "/" + name + ".tmp", comm);
          publish(name);
          vtu_series.emplace_back(time, name);
          if (root)
            {
              std::ostringstream pvd;
              dealii::DataOutBase::write_pvd_record(pvd, vtu_series);
              write_file_atomically(directory + "/" + base_name + ".pvd",
                                    pvd.str());
            }
        }
      if (hdf5)
        {
          const std::string                  name = stem + ".h5";
          dealii::DataOutBase::DataOutFilter filter(
            dealii::DataOutBase::DataOutFilterFlags(merge_vertices,
                                                    merge_vertices));
          data.write_filtered_data(filter);
          data.write_hdf5_parallel(filter,
                                   directory + "/" + name + ".tmp",
                                   comm);
          publish(name);
          xdmf_series.push_back(
            data.create_xdmf_entry(filter, name, time, comm));
          // write_xdmf_file writes on rank 0 only.
          const std::string xdmf = base_name + ".xdmf";
          data.write_xdmf_file(xdmf_series,
                               directory + "/" + xdmf + ".tmp",
                               comm);
          publish(xdmf);
        }
    }
  } // namespace IO
} // namespace perideal
