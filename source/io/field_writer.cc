#include <perideal/io/csv_file.h>
#include <perideal/io/field_writer.h>

#include <deal.II/base/utilities.h>
#include <deal.II/grid/reference_cell.h>

#include <hdf5.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace perideal
{
  namespace IO
  {
    namespace
    {
      /** A field of a point cloud: a name and its columns in the frame's
       * values (three in a row named NAME_x, NAME_y, NAME_z make a vector
       * NAME). */
      struct CloudArray
      {
        std::string  name;
        unsigned int first_column = 0;
        unsigned int n_components = 1;
      };

      std::vector<CloudArray>
      cloud_arrays(const std::vector<std::string> &names)
      {
        std::vector<CloudArray> arrays;
        for (unsigned int c = 0; c < names.size(); ++c)
          {
            const std::string &n = names[c];
            const std::string  base =
              n.size() > 2 ? n.substr(0, n.size() - 2) : std::string();
            if (c + 2 < names.size() && n.size() > 2 &&
                n.substr(n.size() - 2) == "_x" && names[c + 1] == base + "_y" &&
                names[c + 2] == base + "_z")
              {
                arrays.push_back({base, c, 3});
                c += 2;
              }
            else
              arrays.push_back({n, c, 1});
          }
        return arrays;
      }

      /** The values of @p frame as Float32, array by array (each n x
       * n_components, row major), in one pass over the frame. */
      std::vector<float>
      transpose_values(const TimeIntegration::FieldFrame &frame,
                       const std::vector<CloudArray>     &arrays)
      {
        const std::size_t  n        = frame.points.size();
        const unsigned int n_values = frame.names.size();
        std::vector<std::size_t>  base(n_values);
        std::vector<unsigned int> stride(n_values);
        for (const CloudArray &a : arrays)
          for (unsigned int j = 0; j < a.n_components; ++j)
            {
              base[a.first_column + j]   = n * a.first_column + j;
              stride[a.first_column + j] = a.n_components;
            }
        std::vector<float> out(n * n_values);
        for (std::size_t i = 0; i < n; ++i)
          {
            const double *v = &frame.values[i * n_values];
            for (unsigned int c = 0; c < n_values; ++c)
              out[base[c] + i * stride[c]] = static_cast<float>(v[c]);
          }
        return out;
      }

      /** Throw on every process if @p ok is false on one (collective). */
      void
      check_all(const bool ok, const std::string &what, const MPI_Comm comm)
      {
        const unsigned int all_ok =
          dealii::Utilities::MPI::min(ok ? 1u : 0u, comm);
        if (all_ok == 0)
          throw std::runtime_error("cannot write " + what +
                                   " (failed on at least one process)");
      }

      void
      rename_file(const std::string &from, const std::string &to)
      {
        if (std::rename(from.c_str(), to.c_str()) != 0)
          throw std::runtime_error("cannot rename '" + from + "' to '" + to +
                                   "'");
      }

      /**
       * This process's points as a VTU piece in raw appended binary
       * (header_type UInt64): Float32 points, one vertex cell per point,
       * Float32 point data.
       */
      void
      write_cloud_piece(const std::string                 &filename,
                        const TimeIntegration::FieldFrame &frame,
                        const std::vector<CloudArray>     &arrays,
                        const std::vector<float>          &values)
      {
        const std::uint64_t n = frame.points.size();
        std::ostringstream  xml;
        std::uint64_t       offset = 0;
        auto data_array = [&](const std::string &type,
                              const std::string &name,
                              const unsigned int n_components,
                              const std::uint64_t bytes) {
          xml << "        <DataArray type=\"" << type << "\"";
          if (!name.empty())
            xml << " Name=\"" << name << "\"";
          if (n_components > 1)
            xml << " NumberOfComponents=\"" << n_components << "\"";
          xml << " format=\"appended\" offset=\"" << offset << "\"/>\n";
          offset += sizeof(std::uint64_t) + bytes;
        };
        xml << "<?xml version=\"1.0\"?>\n"
            << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" "
               "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
            << "  <UnstructuredGrid>\n"
            << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\""
            << n << "\">\n"
            << "      <Points>\n";
        data_array("Float32", "", 3, 12 * n);
        xml << "      </Points>\n      <Cells>\n";
        data_array("Int32", "connectivity", 1, 4 * n);
        data_array("Int32", "offsets", 1, 4 * n);
        data_array("UInt8", "types", 1, n);
        xml << "      </Cells>\n      <PointData>\n";
        for (const CloudArray &a : arrays)
          data_array("Float32", a.name, a.n_components, 4 * n * a.n_components);
        xml << "      </PointData>\n"
            << "    </Piece>\n"
            << "  </UnstructuredGrid>\n"
            << "  <AppendedData encoding=\"raw\">\n_";

        std::ofstream out(filename, std::ios::binary | std::ios::trunc);
        if (!out)
          throw std::runtime_error("cannot open '" + filename + "'");
        const std::string header = xml.str();
        out.write(header.data(), header.size());
        auto block = [&](const void *data, const std::uint64_t bytes) {
          out.write(reinterpret_cast<const char *>(&bytes), sizeof(bytes));
          out.write(static_cast<const char *>(data), bytes);
        };
        {
          std::vector<float> points(3 * n);
          for (std::uint64_t i = 0; i < n; ++i)
            for (unsigned int d = 0; d < 3; ++d)
              points[3 * i + d] = static_cast<float>(frame.points[i][d]);
          block(points.data(), 12 * n);
        }
        {
          std::vector<std::int32_t> index(n);
          for (std::uint64_t i = 0; i < n; ++i)
            index[i] = static_cast<std::int32_t>(i);
          block(index.data(), 4 * n);
          for (std::uint64_t i = 0; i < n; ++i)
            index[i] = static_cast<std::int32_t>(i + 1);
          block(index.data(), 4 * n);
          const std::vector<std::uint8_t> types(n, 1); // VTK_VERTEX
          block(types.data(), n);
        }
        for (const CloudArray &a : arrays)
          block(&values[n * a.first_column], 4 * n * a.n_components);
        out << "\n  </AppendedData>\n</VTKFile>\n";
        out.close();
        if (!out)
          throw std::runtime_error("cannot write '" + filename + "'");
      }

      /** Throw if an HDF5 call failed. */
      template <typename T>
      T
      h5_check(const T result, const char *what)
      {
        if (result < 0)
          throw std::runtime_error(std::string("HDF5: ") + what + " failed");
        return result;
      }

      /**
       * The cloud of all processes into one HDF5 file through MPI-IO
       * (collective): each process writes its rows from @p offset on.
       */
      void
      write_cloud_hdf5(const std::string                 &filename,
                       const TimeIntegration::FieldFrame &frame,
                       const std::vector<CloudArray>     &arrays,
                       const std::vector<float>          &values,
                       const std::uint64_t                offset,
                       const std::uint64_t                n_total,
                       const MPI_Comm                     comm)
      {
        const hsize_t n    = frame.points.size();
        const hid_t   fapl = h5_check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate");
        h5_check(H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL), "set MPI-IO");
        const hid_t file = H5Fcreate(filename.c_str(),
                                     H5F_ACC_TRUNC,
                                     H5P_DEFAULT,
                                     fapl);
        H5Pclose(fapl);
        h5_check(file, ("creating '" + filename + "'").c_str());
        // Each process writes one contiguous block per dataset: the
        // independent transfer needs no exchange between processes.
        const hid_t dxpl = h5_check(H5Pcreate(H5P_DATASET_XFER), "H5Pcreate");
        h5_check(H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_INDEPENDENT), "set dxpl");
        auto dataset = [&](const std::string &name,
                           const hid_t        type,
                           const hsize_t      n_columns,
                           const void        *data) {
          const hsize_t dims[2]  = {n_total, n_columns};
          const hsize_t start[2] = {offset, 0};
          const hsize_t count[2] = {n, n_columns};
          const hid_t   file_space =
            h5_check(H5Screate_simple(2, dims, nullptr), "H5Screate");
          const hid_t set = h5_check(H5Dcreate2(file,
                                                name.c_str(),
                                                type,
                                                file_space,
                                                H5P_DEFAULT,
                                                H5P_DEFAULT,
                                                H5P_DEFAULT),
                                     "H5Dcreate");
          const hid_t memory_space =
            h5_check(H5Screate_simple(2, count, nullptr), "H5Screate");
          if (n > 0)
            h5_check(H5Sselect_hyperslab(file_space,
                                         H5S_SELECT_SET,
                                         start,
                                         nullptr,
                                         count,
                                         nullptr),
                     "H5Sselect_hyperslab");
          else
            {
              H5Sselect_none(file_space);
              H5Sselect_none(memory_space);
            }
          h5_check(H5Dwrite(set, type, memory_space, file_space, dxpl, data),
                   "H5Dwrite");
          H5Sclose(memory_space);
          H5Dclose(set);
          H5Sclose(file_space);
        };
        dataset("nodes", H5T_NATIVE_DOUBLE, 3, frame.points.data());
        std::vector<std::uint32_t> cells(n);
        for (hsize_t i = 0; i < n; ++i)
          cells[i] = static_cast<std::uint32_t>(offset + i);
        dataset("cells", H5T_NATIVE_UINT32, 1, cells.data());
        for (const CloudArray &a : arrays)
          dataset(a.name,
                  H5T_NATIVE_FLOAT,
                  a.n_components,
                  &values[n * a.first_column]);
        H5Pclose(dxpl);
        h5_check(H5Fclose(file), "H5Fclose");
      }

      /** The <Grid> of a cloud frame in the XDMF series. */
      std::string
      cloud_xdmf_grid(const std::string             &h5_name,
                      const double                   time,
                      const std::uint64_t            n,
                      const std::vector<CloudArray> &arrays)
      {
        std::ostringstream out;
        out << std::setprecision(16);
        const std::string indent = "      ";
        auto item = [&](const std::string &path,
                        const unsigned int n_columns,
                        const std::string &type) {
          out << indent << "    <DataItem Dimensions=\"" << n << " "
              << n_columns << "\" " << type << " Format=\"HDF\">\n"
              << indent << "      " << h5_name << ":/" << path << "\n"
              << indent << "    </DataItem>\n";
        };
        out << indent << "<Grid Name=\"mesh\" GridType=\"Uniform\">\n"
            << indent << "  <Time Value=\"" << time << "\"/>\n"
            << indent << "  <Geometry GeometryType=\"XYZ\">\n";
        item("nodes", 3, "NumberType=\"Float\" Precision=\"8\"");
        out << indent << "  </Geometry>\n"
            << indent << "  <Topology TopologyType=\"Polyvertex\" "
            << "NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n";
        item("cells", 1, "NumberType=\"UInt\" Precision=\"4\"");
        out << indent << "  </Topology>\n";
        for (const CloudArray &a : arrays)
          {
            out << indent << "  <Attribute Name=\"" << a.name
                << "\" AttributeType=\""
                << (a.n_components == 3 ? "Vector" : "Scalar")
                << "\" Center=\"Node\">\n";
            item(a.name, a.n_components, "NumberType=\"Float\" Precision=\"4\"");
            out << indent << "  </Attribute>\n";
          }
        out << indent << "</Grid>\n";
        return out.str();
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
      const std::string stem =
        base_name + "-" + dealii::Utilities::int_to_string(n_frames, 5);
      if (frame.mesh)
        write_mesh(*frame.mesh, time, stem);
      else
        write_cloud(frame, time, stem);
      ++n_frames;
    }



    void
    FieldWriter::write_cloud(const TimeIntegration::FieldFrame &frame,
                             const double                       time,
                             const std::string                 &stem)
    {
      const std::vector<CloudArray> arrays = cloud_arrays(frame.names);
      const std::vector<float>      values = transpose_values(frame, arrays);
      const std::uint64_t           n      = frame.points.size();
      const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
      if (vtu)
        {
          bool ok = true;
          if (n > 0)
            try
              {
                const std::string piece =
                  directory + "/" + stem + "." +
                  dealii::Utilities::int_to_string(rank, 4) + ".vtu";
                write_cloud_piece(piece + ".tmp", frame, arrays, values);
                rename_file(piece + ".tmp", piece);
              }
            catch (const std::exception &)
              {
                ok = false;
              }
          check_all(ok, "the VTU pieces of " + stem, comm);
          publish_vtu(stem,
                      time,
                      n > 0,
                      [&](std::ostream                   &out,
                          const std::vector<std::string> &pieces) {
                        out << "<?xml version=\"1.0\"?>\n"
                            << "<VTKFile type=\"PUnstructuredGrid\" "
                               "version=\"1.0\" byte_order=\"LittleEndian\" "
                               "header_type=\"UInt64\">\n"
                            << "  <PUnstructuredGrid GhostLevel=\"0\">\n"
                            << "    <PPointData>\n";
                        for (const CloudArray &a : arrays)
                          {
                            out << "      <PDataArray type=\"Float32\" Name=\""
                                << a.name << "\"";
                            if (a.n_components > 1)
                              out << " NumberOfComponents=\""
                                  << a.n_components << "\"";
                            out << "/>\n";
                          }
                        out << "    </PPointData>\n"
                            << "    <PPoints>\n"
                            << "      <PDataArray type=\"Float32\" "
                               "NumberOfComponents=\"3\"/>\n"
                            << "    </PPoints>\n";
                        for (const std::string &p : pieces)
                          out << "    <Piece Source=\"" << p << "\"/>\n";
                        out << "  </PUnstructuredGrid>\n</VTKFile>\n";
                      });
        }
      if (hdf5)
        {
          std::uint64_t offset = 0;
          int           ierr =
            MPI_Exscan(&n, &offset, 1, MPI_UINT64_T, MPI_SUM, comm);
          AssertThrowMPI(ierr);
          if (rank == 0)
            offset = 0;
          const std::uint64_t n_total = dealii::Utilities::MPI::sum(n, comm);
          const std::string   name    = stem + ".h5";
          write_cloud_hdf5(directory + "/" + name + ".tmp",
                           frame,
                           arrays,
                           values,
                           offset,
                           n_total,
                           comm);
          check_all(true, name, comm);
          if (rank == 0)
            {
              rename_file(directory + "/" + name + ".tmp",
                          directory + "/" + name);
              xdmf_grids.push_back(
                cloud_xdmf_grid(name, time, n_total, arrays));
              write_xdmf();
            }
        }
    }



    void
    FieldWriter::write_mesh(dealii::DataOut<3> &data,
                            const double        time,
                            const std::string  &stem)
    {
      const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
      const bool         has_cells = !data.get_patches().empty();
      if (vtu)
        {
          // zlib's fastest level: the files are a third larger than with
          // its best, and written several times faster.
          dealii::DataOutBase::VtkFlags flags;
          flags.compression_level = dealii::DataOutBase::VtkFlags::best_speed;
          data.set_flags(flags);
          bool ok = true;
          if (has_cells)
            try
              {
                const std::string piece =
                  directory + "/" + stem + "." +
                  dealii::Utilities::int_to_string(rank, 4) + ".vtu";
                {
                  std::ofstream out(piece + ".tmp",
                                    std::ios::binary | std::ios::trunc);
                  data.write_vtu(out);
                  out.close();
                  if (!out)
                    throw std::runtime_error("cannot write " + piece);
                }
                rename_file(piece + ".tmp", piece);
              }
            catch (const std::exception &)
              {
                ok = false;
              }
          check_all(ok, "the VTU pieces of " + stem, comm);
          publish_vtu(stem,
                      time,
                      has_cells,
                      [&](std::ostream                   &out,
                          const std::vector<std::string> &pieces) {
                        data.write_pvtu_record(out, pieces);
                      });
        }
      if (hdf5)
        {
          const std::string                  name = stem + ".h5";
          dealii::DataOutBase::DataOutFilter filter(
            dealii::DataOutBase::DataOutFilterFlags(true, true));
          data.write_filtered_data(filter);
          data.write_hdf5_parallel(filter,
                                   directory + "/" + name + ".tmp",
                                   comm);
          check_all(true, name, comm);
          const dealii::XDMFEntry entry =
            data.create_xdmf_entry(filter, name, time, comm);
          if (rank == 0)
            {
              rename_file(directory + "/" + name + ".tmp",
                          directory + "/" + name);
              xdmf_grids.push_back(entry.get_xdmf_content(
                3, dealii::ReferenceCells::get_hypercube<3>()));
              write_xdmf();
            }
        }
    }



    void
    FieldWriter::publish_vtu(
      const std::string &stem,
      const double       time,
      const bool         has_piece,
      const std::function<void(std::ostream &, const std::vector<std::string> &)>
        &record)
    {
      const std::vector<unsigned int> has =
        dealii::Utilities::MPI::gather(comm, has_piece ? 1u : 0u, 0);
      if (dealii::Utilities::MPI::this_mpi_process(comm) != 0)
        return;
      std::vector<std::string> pieces;
      for (unsigned int r = 0; r < has.size(); ++r)
        if (has[r])
          pieces.push_back(stem + "." + dealii::Utilities::int_to_string(r, 4) +
                           ".vtu");
      const std::string name = stem + ".pvtu";
      std::ostringstream pvtu;
      record(pvtu, pieces);
      write_file_atomically(directory + "/" + name, pvtu.str());
      vtu_series.emplace_back(time, name);
      std::ostringstream pvd;
      dealii::DataOutBase::write_pvd_record(pvd, vtu_series);
      write_file_atomically(directory + "/" + base_name + ".pvd", pvd.str());
    }



    void
    FieldWriter::write_xdmf() const
    {
      std::ostringstream out;
      out << "<?xml version=\"1.0\" ?>\n"
          << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
          << "<Xdmf Version=\"2.0\">\n"
          << "  <Domain>\n"
          << "    <Grid Name=\"CellTime\" GridType=\"Collection\" "
             "CollectionType=\"Temporal\">\n";
      for (const std::string &grid : xdmf_grids)
        out << grid;
      out << "    </Grid>\n  </Domain>\n</Xdmf>\n";
      write_file_atomically(directory + "/" + base_name + ".xdmf", out.str());
    }
  } // namespace IO
} // namespace perideal
