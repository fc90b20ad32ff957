#include <perideal/base/binary_archive.h>
#include <perideal/base/collective_error.h>
#include <perideal/base/system_error.h>
#include <perideal/io/csv_file.h>
#include <perideal/io/field_writer.h>

#include <deal.II/base/thread_management.h>
#include <deal.II/base/utilities.h>
#include <deal.II/grid/reference_cell.h>

#include <fcntl.h>
#include <hdf5.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace perideal
{
  namespace IO
  {
    namespace
    {
      /** Set once an HDF5 file could not be written or closed. */
      bool file_left_open = false;

      /**
       * A series record (.xdmf, .pvd) grows by @p items put in place of
       * its @p footer, which starts at @p footer_at, with the footer after
       * them, in one pwrite: the file is whole before and after it.
       * Rewritten whole at every frame, a series made a frame's cost grow
       * with the frames before it (15 MB and 8 ms a frame after 6,000
       * frames). False (nothing written) if the file is not the one last
       * written, or the write fails: then it is rewritten whole.
       */
      bool
      append_in_place(const std::string  &path,
                      const std::uint64_t footer_at,
                      const std::string  &footer,
                      const std::string  &items)
      {
        const int fd = ::open(path.c_str(), O_WRONLY);
        if (fd < 0)
          return false;
        struct stat status;
        bool        done = false;
        if (::fstat(fd, &status) == 0 &&
            static_cast<std::uint64_t>(status.st_size) ==
              footer_at + footer.size())
          {
            const std::string tail = items + footer;
            done = ::pwrite(fd, tail.data(), tail.size(), footer_at) ==
                   static_cast<ssize_t>(tail.size());
            // A short write (a full disk, the file size limit) overwrote
            // the footer: put it back in the bytes it had and cut the rest,
            // so that the record stays that of the frames before.
            if (!done)
              {
                (void)!::pwrite(fd, footer.data(), footer.size(), footer_at);
                (void)!::ftruncate(fd, status.st_size);
              }
          }
        ::close(fd);
        return done;
      }

      using CloudArray = TimeIntegration::FieldArray;
      using Geometry   = TimeIntegration::FieldGeometry;

      /** An array of a VTU piece: @p n_components values per point from
       * the frame's values at start + i * stride. */
      struct VtuArray
      {
        std::string  name;
        unsigned int n_components;
        std::size_t  start;
        unsigned int stride;
      };

      /** The VTU arrays of a frame of @p n points: its fields as they are,
       * but a symmetric tensor as its six components, the scalars
       * name_xx, name_xy, ... (ParaView reads six components of a VTU
       * array in another order). */
      std::vector<VtuArray>
      vtu_arrays(const std::vector<CloudArray> &arrays, const std::uint64_t n)
      {
        std::vector<VtuArray> result;
        for (const CloudArray &a : arrays)
          if (a.n_components == 6)
            for (unsigned int k = 0; k < 6; ++k)
              result.push_back({a.name + TimeIntegration::tensor_suffixes[k],
                                1,
                                n * a.first_column + k,
                                6});
          else
            result.push_back(
              {a.name, a.n_components, n * a.first_column, a.n_components});
        return result;
      }

      /**
       * A digest (Base::fnv1a) of every process's @p geometry, in the
       * order of the processes (collective): the same on every process,
       * and the same for two runs only if their geometries are (up to a
       * collision of 2^-64).
       */
      std::uint64_t
      geometry_digest(const Geometry &geometry, const MPI_Comm comm)
      {
        const std::uint64_t sizes[3] = {geometry.nodes_per_cell,
                                        geometry.points.size(),
                                        geometry.connectivity.size()};
        std::uint64_t       h        = Base::fnv1a(sizes, sizeof(sizes));
        h                            = Base::fnv1a(geometry.points.data(),
                        geometry.points.size() * sizeof(dealii::Point<3>),
                        h);
        h                            = Base::fnv1a(geometry.connectivity.data(),
                        geometry.connectivity.size() * sizeof(std::uint32_t),
                        h);
        const std::vector<std::uint64_t> all =
          dealii::Utilities::MPI::all_gather(comm, h);
        return Base::fnv1a(all.data(), all.size() * sizeof(std::uint64_t));
      }

      /** Throw on every process if @p error (this process's reason, empty
       * if it wrote its part) is not empty on one, with that process's
       * reason (collective). */
      void
      check_all(const std::string &error,
                const std::string &what,
                const MPI_Comm     comm)
      {
        const std::vector<std::string> all = Base::gather_errors(comm, error);
        const bool several = dealii::Utilities::MPI::n_mpi_processes(comm) > 1;
        for (unsigned int r = 0; r < all.size(); ++r)
          if (!all[r].empty())
            throw std::runtime_error(
              "cannot write " + what + ": " + all[r] +
              (several ? " (process " + std::to_string(r) + ")" : ""));
      }

      /**
       * This process's part as a VTU piece in raw appended binary
       * (header_type UInt64): Float32 points, Int32 cells (vertices or
       * hexahedra), Float32 point data.
       */
      void
      write_piece(const std::string                 &filename,
                  const Geometry                    &geometry,
                  const std::vector<CloudArray>     &arrays,
                  const Base::HugePageVector<float> &values,
                  internal::WriteBuffers            &buffers)
      {
        const std::uint64_t n       = geometry.points.size();
        const std::uint64_t n_cells = geometry.n_cells();
        const unsigned int  k       = geometry.nodes_per_cell;
        std::ostringstream  xml;
        std::uint64_t       offset     = 0;
        auto                data_array = [&](const std::string  &type,
                              const std::string  &name,
                              const unsigned int  n_components,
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
            << n_cells << "\">\n"
            << "      <Points>\n";
        data_array("Float32", "", 3, 12 * n);
        xml << "      </Points>\n      <Cells>\n";
        data_array("Int32", "connectivity", 1, 4 * n_cells * k);
        data_array("Int32", "offsets", 1, 4 * n_cells);
        data_array("UInt8", "types", 1, n_cells);
        xml << "      </Cells>\n      <PointData>\n";
        const std::vector<VtuArray> point_data = vtu_arrays(arrays, n);
        for (const VtuArray &a : point_data)
          data_array("Float32", a.name, a.n_components, 4 * n * a.n_components);
        xml << "      </PointData>\n"
            << "    </Piece>\n"
            << "  </UnstructuredGrid>\n"
            << "  <AppendedData encoding=\"raw\">\n_";

        errno = 0;
        std::ofstream out(filename, std::ios::binary | std::ios::trunc);
        if (!out)
          throw std::runtime_error("cannot open '" + filename + "'" +
                                   Base::system_reason(errno));
        const std::string header = xml.str();
        out.write(header.data(), header.size());
        auto block = [&](const void *data, const std::uint64_t bytes) {
          out.write(reinterpret_cast<const char *>(&bytes), sizeof(bytes));
          out.write(static_cast<const char *>(data), bytes);
        };
        {
          std::vector<float> &points = buffers.points;
          points.resize(3 * n);
          for (std::uint64_t i = 0; i < n; ++i)
            for (unsigned int d = 0; d < 3; ++d)
              points[3 * i + d] = static_cast<float>(geometry.points[i][d]);
          block(points.data(), 12 * n);
        }
        {
          std::vector<std::int32_t> &offsets = buffers.offsets;
          offsets.resize(n_cells);
          if (k == 1)
            {
              // Vertex i is point i: the connectivity is 0, 1, 2, ...
              for (std::uint64_t i = 0; i < n; ++i)
                offsets[i] = static_cast<std::int32_t>(i);
              block(offsets.data(), 4 * n);
            }
          else
            block(geometry.connectivity.data(), 4 * n_cells * k);
          for (std::uint64_t c = 0; c < n_cells; ++c)
            offsets[c] = static_cast<std::int32_t>((c + 1) * k);
          block(offsets.data(), 4 * n_cells);
          // VTK_VERTEX or VTK_HEXAHEDRON
          buffers.types.assign(n_cells, k == 1 ? 1 : 12);
          block(buffers.types.data(), n_cells);
        }
        for (const VtuArray &a : point_data)
          if (a.stride == a.n_components)
            block(values.data() + a.start, 4 * n * a.n_components);
          else
            {
              // A tensor component: gathered from its field's rows.
              std::vector<float> &component = buffers.component;
              component.resize(n);
              for (std::uint64_t i = 0; i < n; ++i)
                component[i] = values[a.start + i * a.stride];
              block(component.data(), 4 * n);
            }
        out << "\n  </AppendedData>\n</VTKFile>\n";
        out.close();
        if (!out)
          throw std::runtime_error("cannot write '" + filename + "'" +
                                   Base::system_reason(errno));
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
       * Let HDF5 keep the blocks of one open file on its free lists once
       * the file is closed. Each open file has a metadata cache of about
       * 0.5 MB, above HDF5's 64 kB limit per list: it went back to malloc
       * at every close, and the first files each paid its first touch
       * again (128 page faults, about 1.2 ms a file on this machine). The
       * limits of the other lists stay HDF5's defaults.
       */
      void
      keep_file_blocks()
      {
        static const bool done = [] {
          h5_check(H5set_free_list_limits(2 << 20,   // regular, all lists
                                          1 << 20,   // regular, per list
                                          4 << 20,   // array, all lists
                                          256 << 10, // array, per list
                                          16 << 20,  // block, all lists
                                          1 << 20),  // block, per list
                   "H5set_free_list_limits");
          return true;
        }();
        (void)done;
      }

      /**
       * The part of every process into one HDF5 file through MPI-IO
       * (collective): each process writes its rows of the arrays from
       * @p offset (points) on, and if @p with_geometry its rows of "nodes"
       * and "cells" (global point indices) from @p offset and
       * @p cell_offset on. One process writes through HDF5's POSIX driver:
       * the same file, without the 5 ms of an MPI-IO open and close.
       */
      std::string
      write_hdf5(const std::string                 &filename,
                 const Geometry                    &geometry,
                 const bool                         with_geometry,
                 const std::vector<CloudArray>     &arrays,
                 const Base::HugePageVector<float> &values,
                 const std::uint64_t                offset,
                 const std::uint64_t                n_total,
                 const std::uint64_t                cell_offset,
                 const std::uint64_t                n_cells_total,
                 const MPI_Comm                     comm,
                 std::vector<std::uint32_t>        &cells)
      {
        keep_file_blocks();
        // A failure (a full disk) is noted, not thrown: every process
        // still makes the collective calls and closes what it opened, and
        // the caller stops all of them alike. An HDF5 file left open would
        // crash HDF5's own close in MPI_Finalize.
        std::string failure;
        auto        note = [&](const auto result, const char *what) {
          if (result < 0 && failure.empty())
            failure =
              std::string("HDF5: ") + what + " failed" +
              (errno == ENOSPC || errno == EFBIG ? Base::system_reason(errno) :
                                                          std::string());
          return result;
        };
        const hsize_t n    = geometry.points.size();
        const bool  serial = dealii::Utilities::MPI::n_mpi_processes(comm) == 1;
        const hid_t fapl   = h5_check(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate");
        if (!serial)
          h5_check(H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL), "set MPI-IO");
        errno = 0;
        const hid_t file =
          H5Fcreate(filename.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
        H5Pclose(fapl);
        if (file < 0)
          {
            note(file, ("creating '" + filename + "'").c_str());
            return failure;
          }
        // Each process writes one contiguous block per dataset: the
        // independent transfer needs no exchange between processes.
        const hid_t dxpl = h5_check(H5Pcreate(H5P_DATASET_XFER), "H5Pcreate");
        if (!serial)
          h5_check(H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_INDEPENDENT), "set dxpl");
        auto dataset = [&](const std::string &name,
                           const hid_t        type,
                           const hsize_t      n_rows_total,
                           const hsize_t      first_row,
                           const hsize_t      n_rows,
                           const hsize_t      n_columns,
                           const void        *data) {
          const hsize_t dims[2]      = {n_rows_total, n_columns};
          const hsize_t start[2]     = {first_row, 0};
          const hsize_t count[2]     = {n_rows, n_columns};
          const hid_t   file_space   = H5Screate_simple(2, dims, nullptr);
          const hid_t   set          = note(H5Dcreate2(file,
                                            name.c_str(),
                                            type,
                                            file_space,
                                            H5P_DEFAULT,
                                            H5P_DEFAULT,
                                            H5P_DEFAULT),
                                 "H5Dcreate");
          const hid_t   memory_space = H5Screate_simple(2, count, nullptr);
          if (n_rows > 0)
            H5Sselect_hyperslab(
              file_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
          else
            {
              H5Sselect_none(file_space);
              H5Sselect_none(memory_space);
            }
          if (set >= 0)
            {
              note(H5Dwrite(set, type, memory_space, file_space, dxpl, data),
                   "H5Dwrite");
              H5Dclose(set);
            }
          H5Sclose(memory_space);
          H5Sclose(file_space);
        };
        if (with_geometry)
          {
            dataset("nodes",
                    H5T_NATIVE_DOUBLE,
                    n_total,
                    offset,
                    n,
                    3,
                    geometry.points.data());
            const unsigned int  k = geometry.nodes_per_cell;
            const std::uint64_t m = geometry.n_cells();
            cells.resize(m * k);
            for (std::uint64_t c = 0; c < m * k; ++c)
              cells[c] = static_cast<std::uint32_t>(
                offset + (k == 1 ? c : geometry.connectivity[c]));
            dataset("cells",
                    H5T_NATIVE_UINT32,
                    n_cells_total,
                    cell_offset,
                    m,
                    k,
                    cells.data());
          }
        for (const CloudArray &a : arrays)
          dataset(a.name,
                  H5T_NATIVE_FLOAT,
                  n_total,
                  offset,
                  n,
                  a.n_components,
                  values.data() + n * a.first_column);
        H5Pclose(dxpl);
        // After a failed write HDF5's file object is beyond repair: its
        // close fails, and the library's shutdown (H5close(), or
        // MPI_Finalize's) crashes on it. The process must end without
        // that shutdown (hdf5_left_open()).
        if (note(H5Fclose(file), "H5Fclose") < 0 || !failure.empty())
          file_left_open = true;
        return failure;
      }

      /** Bytes of write_piece()'s file for @p geometry and @p arrays,
       * its XML header taken as 1 kB and 100 B per array. */
      double
      piece_bytes(const Geometry                &geometry,
                  const std::vector<CloudArray> &arrays)
      {
        const double n = geometry.points.size(), n_cells = geometry.n_cells();
        double       columns = 0;
        for (const CloudArray &a : arrays)
          columns += a.n_components;
        return 1024. + 100. * (arrays.size() + 4) + 12. * n + 4. * columns * n +
               (4. * geometry.nodes_per_cell + 5.) * n_cells;
      }



      /**
       * Whether @p bytes more fit in @p directory: its file system's free
       * space and the process's file size limit (a full disk makes HDF5
       * fail beyond repair, see write_hdf5()). Empty if so, else why not.
       * The file size limit is of one file, @p largest_file of the bytes.
       */
      std::string
      lack_of_space(const std::string &directory,
                    const double       bytes,
                    const double       largest_file)
      {
        struct statvfs fs;
        if (statvfs(directory.c_str(), &fs) == 0 &&
            static_cast<double>(fs.f_bavail) * fs.f_frsize < bytes)
          return "the file system of '" + directory + "' has " +
                 std::to_string(static_cast<double>(fs.f_bavail) * fs.f_frsize /
                                1e6) +
                 " MB free, the frame needs about " +
                 std::to_string(bytes / 1e6) + " MB (disk full)";
        struct rlimit limit;
        if (getrlimit(RLIMIT_FSIZE, &limit) == 0 &&
            limit.rlim_cur != RLIM_INFINITY &&
            static_cast<double>(limit.rlim_cur) < largest_file)
          return "the file size limit (ulimit -f) is " +
                 std::to_string(static_cast<double>(limit.rlim_cur) / 1e6) +
                 " MB, a file of the frame needs about " +
                 std::to_string(largest_file / 1e6) + " MB";
        return "";
      }

      /** The <Grid> of a frame in the XDMF series: the arrays in
       * @p h5_name, the nodes and cells in @p geometry_name. */
      std::string
      xdmf_grid(const std::string             &h5_name,
                const std::string             &geometry_name,
                const double                   time,
                const std::uint64_t            n,
                const std::uint64_t            n_cells,
                const unsigned int             nodes_per_cell,
                const std::vector<CloudArray> &arrays)
      {
        std::ostringstream out;
        out << std::setprecision(16);
        const std::string indent = "      ";
        auto              item   = [&](const std::string  &file,
                        const std::string  &path,
                        const std::uint64_t n_rows,
                        const unsigned int  n_columns,
                        const std::string  &type) {
          out << indent << "    <DataItem Dimensions=\"" << n_rows << " "
              << n_columns << "\" " << type << " Format=\"HDF\">\n"
              << indent << "      " << file << ":/" << path << "\n"
              << indent << "    </DataItem>\n";
        };
        out << indent << "<Grid Name=\"mesh\" GridType=\"Uniform\">\n"
            << indent << "  <Time Value=\"" << time << "\"/>\n"
            << indent << "  <Geometry GeometryType=\"XYZ\">\n";
        item(
          geometry_name, "nodes", n, 3, "NumberType=\"Float\" Precision=\"8\"");
        out << indent << "  </Geometry>\n"
            << indent << "  <Topology TopologyType=\""
            << (nodes_per_cell == 1 ? "Polyvertex" : "Hexahedron")
            << "\" NumberOfElements=\"" << n_cells << "\" NodesPerElement=\""
            << nodes_per_cell << "\">\n";
        item(geometry_name,
             "cells",
             n_cells,
             nodes_per_cell,
             "NumberType=\"UInt\" Precision=\"4\"");
        out << indent << "  </Topology>\n";
        for (const CloudArray &a : arrays)
          {
            out << indent << "  <Attribute Name=\"" << a.name
                << "\" AttributeType=\""
                << (a.n_components == 6 ? "Tensor6" :
                    a.n_components == 3 ? "Vector" :
                                          "Scalar")
                << "\" Center=\"Node\">\n";
            item(h5_name,
                 a.name,
                 n,
                 a.n_components,
                 "NumberType=\"Float\" Precision=\"4\"");
            out << indent << "  </Attribute>\n";
          }
        out << indent << "</Grid>\n";
        return out.str();
      }
    } // namespace



    bool
    hdf5_left_open()
    {
      return file_left_open;
    }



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
    {
      // Errors reach the user as one line of ours, not HDF5's stack.
      H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    }



    void
    FieldWriter::write(const TimeIntegration::FieldFrame &frame,
                       const double                       time)
    {
      if (!vtu && !hdf5)
        return;
      AssertThrow(frame.n_points() == frame.geometry->points.size(),
                  dealii::ExcMessage("a field frame's values do not match "
                                     "its geometry"));
      const std::string stem =
        base_name + "-" + dealii::Utilities::int_to_string(n_frames, 5);
      write_parts(frame.geometry, frame.arrays, frame.values, time, stem);
      ++n_frames;
    }



    bool
    FieldWriter::hdf5_has_geometry(
      const std::shared_ptr<const Geometry> &geometry)
    {
      // A region does not change a geometry once it is in a frame: the
      // same object is the same geometry.
      const bool same_object = hdf5_geometry.lock() == geometry;
      hdf5_geometry          = geometry;
      if (dealii::Utilities::MPI::min(same_object ? 1u : 0u, comm) == 1)
        return true;
      // A new object (or a restart): compare the contents.
      const std::uint64_t digest = geometry_digest(*geometry, comm);
      const bool          same =
        !hdf5_geometry_file.empty() && digest == hdf5_geometry_digest;
      hdf5_geometry_digest = digest;
      return same;
    }



    void
    FieldWriter::write_parts(
      const std::shared_ptr<const Geometry> &geometry_pointer,
      const std::vector<CloudArray>         &arrays,
      const Base::HugePageVector<float>     &values,
      const double                           time,
      const std::string                     &stem)
    {
      const Geometry     &geometry = *geometry_pointer;
      const std::uint64_t n        = geometry.points.size();
      const unsigned int  rank = dealii::Utilities::MPI::this_mpi_process(comm);
      const bool with_geometry = hdf5 && !hdf5_has_geometry(geometry_pointer);
      const FrameCensus frame_census = census(geometry, arrays);
      check_room(geometry, arrays, stem, with_geometry, frame_census);
      // This process's VTU piece: local files only, no MPI call.
      std::string piece_error;
      const auto  write_own_piece = [&]() -> bool {
        if (n == 0)
          return true;
        const std::string piece = directory + "/" + stem + "." +
                                  dealii::Utilities::int_to_string(rank, 4) +
                                  ".vtu";
        try
          {
            write_piece(piece + ".tmp", geometry, arrays, values, buffers);
            // Swapped, not renamed over an earlier run's piece: ext4
            // would flush the new one first (1-2 ms a frame here).
            put_in_place(piece + ".tmp", piece, Replace::swap);
            return true;
          }
        catch (const std::exception &e)
          {
            piece_error = e.what();
            std::remove((piece + ".tmp").c_str());
            return false;
          }
      };
      // With both formats the piece is written on a task beside the HDF5
      // file: two writers of the same values, each on one core (this
      // thread keeps the HDF5 and MPI calls). With one thread allowed the
      // task runs at once, before the HDF5 file.
      dealii::Threads::Task<bool> piece;
      bool                        piece_written = true;
      if (vtu && hdf5)
        piece = dealii::Threads::new_task(write_own_piece);
      else if (vtu)
        piece_written = write_own_piece();
      if (hdf5)
        try
          {
            write_hdf5_part(geometry_pointer,
                            arrays,
                            values,
                            time,
                            stem,
                            with_geometry,
                            frame_census);
          }
        catch (...)
          {
            if (piece.joinable())
              piece.join();
            throw;
          }
      if (vtu)
        {
          if (piece.joinable())
            piece_written = piece.return_value();
          check_all(piece_written       ? std::string() :
                    piece_error.empty() ? std::string("the write failed") :
                                          piece_error,
                    "the VTU piece of " + stem,
                    comm);
          publish_vtu(stem, time, n > 0, arrays);
        }
    }



    FieldWriter::FrameCensus
    FieldWriter::census(const Geometry                &geometry,
                        const std::vector<CloudArray> &arrays) const
    {
      // Each process's points, cells, arrays and piece bytes, to all.
      const std::uint64_t local[4] = {
        geometry.points.size(),
        geometry.n_cells(),
        arrays.size(),
        vtu ? static_cast<std::uint64_t>(piece_bytes(geometry, arrays)) : 0};
      const unsigned int n_processes =
        dealii::Utilities::MPI::n_mpi_processes(comm);
      const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
      std::vector<std::uint64_t> all(4 * n_processes);
      const int                  ierr = MPI_Allgather(
        local, 4, MPI_UINT64_T, all.data(), 4, MPI_UINT64_T, comm);
      AssertThrowMPI(ierr);
      FrameCensus result;
      for (unsigned int p = 0; p < n_processes; ++p)
        {
          const std::uint64_t *q = &all[4 * p];
          if (p < rank)
            {
              result.point_offset += q[0];
              result.cell_offset += q[1];
            }
          result.n_points += q[0];
          result.n_cells += q[1];
          result.same_arrays = result.same_arrays && q[2] == all[2];
          result.pieces += q[3];
          result.largest_piece =
            std::max(result.largest_piece, static_cast<double>(q[3]));
        }
      return result;
    }



    void
    FieldWriter::check_room(const Geometry                &geometry,
                            const std::vector<CloudArray> &arrays,
                            const std::string             &stem,
                            const bool                     hdf5_geometry,
                            const FrameCensus             &census) const
    {
      // Both formats' files of the frame, known before they are written:
      // refused at once when they cannot fit, before HDF5 fails on them.
      // All processes' VTU pieces (the census), the HDF5 file, and the
      // growth of the .pvtu, .pvd and .xdmf records.
      const double pieces        = census.pieces;
      const double largest_piece = census.largest_piece;
      const double records = (vtu + hdf5) * (4096. + 300. * arrays.size());
      double       h5      = 0;
      if (hdf5)
        {
          const double n       = census.n_points;
          const double n_cells = census.n_cells;
          double       columns = 0;
          for (const CloudArray &a : arrays)
            columns += a.n_components;
          h5 =
            4. * columns * n +
            (hdf5_geometry ? 24. * n + 4. * geometry.nodes_per_cell * n_cells :
                             0.) +
            4096. + 1024. * (arrays.size() + 2);
        }
      const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
      const std::string  no_room = dealii::Utilities::MPI::broadcast(
        comm,
        rank == 0 ? lack_of_space(directory,
                                  pieces + h5 + records,
                                  std::max(largest_piece, h5)) :
                     std::string(),
        0);
      if (!no_room.empty())
        throw std::runtime_error("cannot write frame " + stem + ": " + no_room);
    }



    void
    FieldWriter::write_hdf5_part(
      const std::shared_ptr<const Geometry> &geometry_pointer,
      const std::vector<CloudArray>         &arrays,
      const Base::HugePageVector<float>     &values,
      const double                           time,
      const std::string                     &stem,
      const bool                             with_geometry,
      const FrameCensus                     &census)
    {
      const Geometry     &geometry = *geometry_pointer;
      const unsigned int  rank = dealii::Utilities::MPI::this_mpi_process(comm);
      const std::uint64_t n_total       = census.n_points;
      const std::uint64_t n_cells_total = census.n_cells;
      // The datasets are created collectively: a process with other
      // arrays would leave the others waiting in HDF5 for ever.
      AssertThrow(census.same_arrays,
                  dealii::ExcMessage("the processes' field frames of '" + stem +
                                     "' hold different arrays"));
      const std::string name = stem + ".h5";
      if (with_geometry)
        hdf5_geometry_file = name;
      const std::string failure = write_hdf5(directory + "/" + name + ".tmp",
                                             geometry,
                                             with_geometry,
                                             arrays,
                                             values,
                                             census.point_offset,
                                             n_total,
                                             census.cell_offset,
                                             n_cells_total,
                                             comm,
                                             buffers.cells);
      if (!failure.empty())
        std::remove((directory + "/" + name + ".tmp").c_str());
      check_all(failure, name, comm);
      // Rank 0 writes the series record; its failure reaches every process.
      Base::collectively(comm, [&]() {
        if (rank != 0)
          return;
        {
          put_in_place(directory + "/" + name + ".tmp",
                       directory + "/" + name,
                       Replace::swap);
          xdmf_grids.push_back(xdmf_grid(name,
                                         hdf5_geometry_file,
                                         time,
                                         n_total,
                                         n_cells_total,
                                         geometry.nodes_per_cell,
                                         arrays));
          write_xdmf();
        }
      });
    }



    void
    FieldWriter::publish_vtu(const std::string             &stem,
                             const double                   time,
                             const bool                     has_piece,
                             const std::vector<CloudArray> &arrays)
    {
      const std::vector<unsigned int> has =
        dealii::Utilities::MPI::gather(comm, has_piece ? 1u : 0u, 0);
      // Rank 0 writes the records; its failure reaches every process.
      Base::collectively(comm, [&]() {
        if (dealii::Utilities::MPI::this_mpi_process(comm) != 0)
          return;
        std::ostringstream out;
        out << "<?xml version=\"1.0\"?>\n"
            << "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" "
               "byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
            << "  <PUnstructuredGrid GhostLevel=\"0\">\n"
            << "    <PPointData>\n";
        for (const VtuArray &a : vtu_arrays(arrays, 0))
          {
            out << "      <PDataArray type=\"Float32\" Name=\"" << a.name
                << "\"";
            if (a.n_components > 1)
              out << " NumberOfComponents=\"" << a.n_components << "\"";
            out << "/>\n";
          }
        out << "    </PPointData>\n"
            << "    <PPoints>\n"
            << "      <PDataArray type=\"Float32\" NumberOfComponents=\"3\"/>\n"
            << "    </PPoints>\n";
        for (unsigned int r = 0; r < has.size(); ++r)
          if (has[r])
            out << "    <Piece Source=\"" << stem << "."
                << dealii::Utilities::int_to_string(r, 4) << ".vtu\"/>\n";
        out << "  </PUnstructuredGrid>\n</VTKFile>\n";
        const std::string name = stem + ".pvtu";
        write_file_atomically(directory + "/" + name, out.str(), Replace::swap);
        vtu_series.emplace_back(time, name);
        const std::string path   = directory + "/" + base_name + ".pvd";
        const std::string footer = "  </Collection>\n</VTKFile>\n";
        if (pvd_written > 0 && pvd_written < vtu_series.size())
          {
            // The new entries as deal.II writes them.
            std::ostringstream record;
            dealii::DataOutBase::write_pvd_record(
              record,
              std::vector<std::pair<double, std::string>>(vtu_series.begin() +
                                                            pvd_written,
                                                          vtu_series.end()));
            const std::string text  = record.str();
            const std::size_t begin = text.find("    <DataSet");
            const std::size_t end   = text.rfind(footer);
            if (begin != std::string::npos && end != std::string::npos &&
                end > begin)
              {
                const std::string items = text.substr(begin, end - begin);
                if (append_in_place(path, pvd_footer_at, footer, items))
                  {
                    pvd_footer_at += items.size();
                    pvd_written = vtu_series.size();
                    return;
                  }
              }
          }
        std::ostringstream pvd;
        dealii::DataOutBase::write_pvd_record(pvd, vtu_series);
        const std::string text = pvd.str();
        write_file_atomically(path, text, Replace::swap);
        const std::size_t at = text.rfind(footer);
        pvd_footer_at        = at == std::string::npos ? 0 : at;
        pvd_written          = at == std::string::npos ? 0 : vtu_series.size();
      });
    }



    void
    FieldWriter::write_xdmf() const
    {
      const std::string path   = directory + "/" + base_name + ".xdmf";
      const std::string footer = "    </Grid>\n  </Domain>\n</Xdmf>\n";
      // New grids go in place, over the footer, when the file is the one
      // last written: rewritten whole at every frame, the series made a
      // frame's cost grow with the frames before it (15 MB and 8 ms a
      // frame after 6,000 frames). One pwrite of the grids and the footer:
      // the file is whole before and after it.
      if (xdmf_grids_written > 0 && xdmf_grids_written < xdmf_grids.size())
        {
          std::string grids;
          for (std::size_t k = xdmf_grids_written; k < xdmf_grids.size(); ++k)
            grids += xdmf_grids[k];
          if (append_in_place(path, xdmf_footer_at, footer, grids))
            {
              xdmf_footer_at += grids.size();
              xdmf_grids_written = xdmf_grids.size();
              return;
            }
        }
      std::ostringstream out;
      out << "<?xml version=\"1.0\" ?>\n"
          << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
          << "<Xdmf Version=\"2.0\">\n"
          << "  <Domain>\n"
          << "    <Grid Name=\"CellTime\" GridType=\"Collection\" "
             "CollectionType=\"Temporal\">\n";
      for (const std::string &grid : xdmf_grids)
        out << grid;
      out << footer;
      const std::string text = out.str();
      write_file_atomically(path, text, Replace::swap);
      xdmf_footer_at     = text.size() - footer.size();
      xdmf_grids_written = xdmf_grids.size();
    }



    void
    FieldWriter::save_state(Base::ArchiveWriter &out) const
    {
      out.tag("field series " + base_name);
      out.write(n_frames);
      out.write<std::uint64_t>(vtu_series.size());
      for (const auto &[time, name] : vtu_series)
        {
          out.write(time);
          out.write(name);
        }
      out.write<std::uint64_t>(xdmf_grids.size());
      for (const std::string &grid : xdmf_grids)
        out.write(grid);
      out.write(hdf5_geometry_file);
      out.write(hdf5_geometry_digest);
    }



    void
    FieldWriter::load_state(Base::ArchiveReader &in)
    {
      in.tag("field series " + base_name);
      in.read(n_frames);
      vtu_series.resize(in.get<std::uint64_t>());
      for (auto &[time, name] : vtu_series)
        {
          in.read(time);
          in.read(name);
        }
      xdmf_grids.resize(in.get<std::uint64_t>());
      for (std::string &grid : xdmf_grids)
        in.read(grid);
      in.read(hdf5_geometry_file);
      in.read(hdf5_geometry_digest);
      hdf5_geometry.reset();
      // Frames of the series removed since the checkpoint are left out of
      // the records, which would name them; without the file that holds
      // the geometry the next frame writes it again (every process: the
      // HDF5 file is written collectively).
      bool geometry_missing = false;
      if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        {
          const auto exists = [&](const std::string &name) {
            return std::filesystem::exists(directory + "/" + name);
          };
          std::vector<std::string> missing;
          const std::size_t        n_vtu = vtu_series.size(),
                            n_xdmf       = xdmf_grids.size();
          for (auto it = vtu_series.begin(); it != vtu_series.end();)
            if (exists(it->second))
              ++it;
            else
              {
                missing.push_back(it->second);
                it = vtu_series.erase(it);
              }
          for (auto it = xdmf_grids.begin(); it != xdmf_grids.end();)
            {
              // A grid names its HDF5 files as "name.h5:/dataset".
              std::string absent;
              std::size_t at   = 0;
              const auto &grid = *it;
              while (absent.empty() &&
                     (at = grid.find(".h5:/", at)) != std::string::npos)
                {
                  const std::size_t begin = grid.find_last_of(" \n", at) + 1;
                  const std::string file  = grid.substr(begin, at + 3 - begin);
                  if (!exists(file))
                    absent = file;
                  at += 5;
                }
              if (absent.empty())
                ++it;
              else
                {
                  missing.push_back(absent);
                  it = xdmf_grids.erase(it);
                }
            }
          geometry_missing =
            !hdf5_geometry_file.empty() && !exists(hdf5_geometry_file);
          std::sort(missing.begin(), missing.end());
          missing.erase(std::unique(missing.begin(), missing.end()),
                        missing.end());
          if (!missing.empty())
            {
              std::cout << "  warning: " << missing.size() << " file"
                        << (missing.size() > 1 ? "s" : "") << " of the "
                        << base_name << " series before the checkpoint "
                        << (missing.size() > 1 ? "are" : "is")
                        << " missing (first '" << missing.front()
                        << "'): the frames that need them are left out";
              if (vtu)
                std::cout << ", " << n_vtu - vtu_series.size() << " of "
                          << n_vtu << " in " << base_name << ".pvd";
              if (hdf5)
                std::cout << ", " << n_xdmf - xdmf_grids.size() << " of "
                          << n_xdmf << " in " << base_name
                          << ".xdmf (a frame needs the file with the "
                             "geometry too)";
              std::cout << std::endl;
            }
        }
      if (dealii::Utilities::MPI::broadcast(comm, geometry_missing, 0))
        hdf5_geometry_file.clear();
      if (dealii::Utilities::MPI::this_mpi_process(comm) != 0)
        return;
      if (vtu && !vtu_series.empty())
        {
          std::ostringstream pvd;
          dealii::DataOutBase::write_pvd_record(pvd, vtu_series);
          write_file_atomically(directory + "/" + base_name + ".pvd",
                                pvd.str());
        }
      if (hdf5 && !xdmf_grids.empty())
        write_xdmf();
    }
  } // namespace IO
} // namespace perideal
