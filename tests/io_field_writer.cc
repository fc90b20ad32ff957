// IO::FieldWriter writes the HDF5 nodes and cells only when the geometry
// changes: frames on the same geometry object, or on a new object with the
// same points, name the first frame's file for their nodes and hold no
// nodes of their own; a changed geometry (on one process only, in the
// parallel run) is written again by every process; a writer resumed from
// its checkpoint state keeps naming the earlier file for an equal
// geometry and writes a changed one. Every reference of the XDMF series
// resolves to a dataset of the shape it states. A run into a directory
// that holds an earlier run's frames replaces them (VTU pieces, .pvtu and
// HDF5 files) and leaves no temporary file behind.

#include <perideal/base/binary_archive.h>
#include <perideal/io/field_writer.h>

#include "tests.h"
#include <hdf5.h>

#include <algorithm>
#include <limits>
#include <regex>

using namespace dealii;
using namespace perideal;

namespace
{
  std::shared_ptr<const TimeIntegration::FieldGeometry>
  cloud(const unsigned int rank, const double shift)
  {
    auto g = std::make_shared<TimeIntegration::FieldGeometry>();
    for (unsigned int i = 0; i < 5 + rank; ++i)
      g->points.emplace_back(i + 10. * rank + shift, 0.5 * i, 0.);
    return g;
  }

  TimeIntegration::FieldFrame
  frame(const std::shared_ptr<const TimeIntegration::FieldGeometry> &g,
        const double value = 0.25)
  {
    TimeIntegration::FieldFrame f;
    f.geometry = g;
    f.set_columns({"damage"}, g->points.size());
    std::fill(f.values.begin(), f.values.end(), value);
    return f;
  }

  /** The first value of dataset @p name in HDF5 file @p filename (NaN if
   * there is none). */
  float
  first_value(const std::string &filename, const std::string &name)
  {
    float       value = std::numeric_limits<float>::quiet_NaN();
    const hid_t h5    = H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (h5 >= 0 && H5Lexists(h5, name.c_str(), H5P_DEFAULT) > 0)
      {
        const hid_t        set = H5Dopen2(h5, name.c_str(), H5P_DEFAULT);
        std::vector<float> all(H5Dget_storage_size(set) / sizeof(float));
        if (!all.empty() && H5Dread(set,
                                    H5T_NATIVE_FLOAT,
                                    H5S_ALL,
                                    H5S_ALL,
                                    H5P_DEFAULT,
                                    all.data()) >= 0)
          value = all[0];
        H5Dclose(set);
      }
    if (h5 >= 0)
      H5Fclose(h5);
    return value;
  }

  /** Whether file @p filename holds the raw Float32 bytes of @p value
   * @p n times in a row (a VTU piece's appended data). */
  bool
  holds_values(const std::string &filename,
               const float        value,
               const unsigned int n)
  {
    std::ifstream     in(filename, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)),
                           std::istreambuf_iterator<char>());
    std::string       run;
    for (unsigned int i = 0; i < n; ++i)
      run.append(reinterpret_cast<const char *>(&value), sizeof(value));
    return text.find(run) != std::string::npos;
  }

  /** Per frame of the series, the file named for its nodes and the one
   * named for its fields; every reference checked against its file. */
  std::vector<std::pair<std::string, std::string>>
  series(const std::string &directory, bool &references_resolve)
  {
    std::ifstream     in(directory + "/pd_fields.xdmf");
    const std::string text((std::istreambuf_iterator<char>(in)),
                           std::istreambuf_iterator<char>());
    std::vector<std::pair<std::string, std::string>> frames;
    const std::regex item("Dimensions=\"(\\d+) (\\d+)\"[^>]*>\\s*([^:\\s]+):/"
                          "(\\w+)");
    std::size_t      start = 0;
    while ((start = text.find("<Grid Name=\"mesh\"", start)) !=
           std::string::npos)
      {
        const std::size_t end  = text.find("</Grid>", start);
        const std::string grid = text.substr(start, end - start);
        std::pair<std::string, std::string> files;
        for (std::sregex_iterator m(grid.begin(), grid.end(), item), stop;
             m != stop;
             ++m)
          {
            const std::string file = (*m)[3], path = (*m)[4];
            if (path == "nodes")
              files.first = file;
            else if (path == "damage")
              files.second = file;
            const hid_t h5 = H5Fopen((directory + "/" + file).c_str(),
                                     H5F_ACC_RDONLY,
                                     H5P_DEFAULT);
            bool ok = h5 >= 0 && H5Lexists(h5, path.c_str(), H5P_DEFAULT) > 0;
            if (ok)
              {
                const hid_t set   = H5Dopen2(h5, path.c_str(), H5P_DEFAULT);
                const hid_t space = H5Dget_space(set);
                hsize_t     dims[2];
                ok = H5Sget_simple_extent_dims(space, dims, nullptr) == 2 &&
                     dims[0] == std::stoul((*m)[1]) &&
                     dims[1] == std::stoul((*m)[2]);
                H5Sclose(space);
                H5Dclose(set);
              }
            if (h5 >= 0)
              H5Fclose(h5);
            references_resolve = references_resolve && ok;
          }
        frames.push_back(files);
        start = end;
      }
    return frames;
  }

  bool
  has_nodes(const std::string &filename)
  {
    const hid_t h5  = H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const bool  has = h5 >= 0 && H5Lexists(h5, "nodes", H5P_DEFAULT) > 0;
    if (h5 >= 0)
      H5Fclose(h5);
    return has;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  const unsigned int rank = Utilities::MPI::this_mpi_process(comm);
  if (rank == 0)
    perideal_tests::initlog();
  const std::string directory = "field_writer_output";
  if (rank == 0)
    {
      std::filesystem::remove_all(directory);
      std::filesystem::create_directory(directory);
    }
  MPI_Barrier(comm);

  const auto a = cloud(rank, 0.);
  {
    IO::FieldWriter writer(directory, "pd_fields", false, true, comm);
    writer.write(frame(a), 0.);               // frame 0: geometry written
    writer.write(frame(a), 1.);               // same object
    writer.write(frame(cloud(rank, 0.)), 2.); // new object, same points
    // Frame 3: changed on the last process only.
    const unsigned int last = Utilities::MPI::n_mpi_processes(comm) - 1;
    const auto         b    = rank == last ? cloud(rank, 1.) : a;
    writer.write(frame(b), 3.);
    writer.write(frame(b), 4.);
    if (rank == 0)
      {
        Base::ArchiveWriter out(directory + "/state.bin");
        writer.save_state(out);
        out.close();
      }
  }
  MPI_Barrier(comm);
  {
    // Resumed from the state after frame 4, on the geometry of frame 3,
    // then on the first one again.
    IO::FieldWriter     writer(directory, "pd_fields", false, true, comm);
    Base::ArchiveReader in(directory + "/state.bin");
    writer.load_state(in);
    const unsigned int last = Utilities::MPI::n_mpi_processes(comm) - 1;
    writer.write(frame(rank == last ? cloud(rank, 1.) : cloud(rank, 0.)), 5.);
    writer.write(frame(cloud(rank, 0.)), 6.);
  }
  MPI_Barrier(comm);

  // Two runs into one directory, the second with other values.
  const std::string rerun = "field_writer_rerun";
  if (rank == 0)
    {
      std::filesystem::remove_all(rerun);
      std::filesystem::create_directory(rerun);
    }
  MPI_Barrier(comm);
  for (const double value : {0.25, 0.75})
    {
      IO::FieldWriter writer(rerun, "pd_fields", true, true, comm);
      writer.write(frame(a, value), 0.);
      writer.write(frame(a, value), 1.);
    }
  MPI_Barrier(comm);
  const std::string piece =
    rerun + "/pd_fields-00001." + Utilities::int_to_string(rank, 4) + ".vtu";
  const bool piece_replaced = holds_values(piece, 0.75f, a->points.size()) &&
                              !holds_values(piece, 0.25f, a->points.size());
  const bool all_pieces_replaced =
    Utilities::MPI::min(piece_replaced ? 1u : 0u, comm) == 1;

  if (rank != 0)
    return 0;
  unsigned int n_temporary = 0;
  for (const auto &entry : std::filesystem::directory_iterator(rerun))
    n_temporary += entry.path().extension() == ".tmp";
  perideal_tests::check(
    all_pieces_replaced &&
      first_value(rerun + "/pd_fields-00000.h5", "damage") == 0.75f &&
      first_value(rerun + "/pd_fields-00001.h5", "damage") == 0.75f,
    "a second run replaces the first run's VTU pieces and HDF5 files");
  perideal_tests::check(n_temporary == 0,
                        "no temporary file left",
                        std::to_string(n_temporary));
  bool                     resolve        = true;
  const auto               frames         = series(directory, resolve);
  std::vector<std::string> expected_nodes = {"pd_fields-00000.h5",
                                             "pd_fields-00000.h5",
                                             "pd_fields-00000.h5",
                                             "pd_fields-00003.h5",
                                             "pd_fields-00003.h5",
                                             "pd_fields-00003.h5",
                                             "pd_fields-00006.h5"};
  bool nodes_as_expected = frames.size() == expected_nodes.size();
  bool fields_own        = frames.size() == expected_nodes.size();
  for (unsigned int f = 0; f < frames.size() && nodes_as_expected; ++f)
    {
      nodes_as_expected = frames[f].first == expected_nodes[f];
      fields_own        = fields_own && frames[f].second ==
                                   "pd_fields-0000" + std::to_string(f) + ".h5";
    }
  std::string listing;
  for (const auto &[nodes, fields] : frames)
    listing += nodes + " ";
  perideal_tests::check(nodes_as_expected,
                        "nodes named from frames 0, 3 and 6",
                        listing);
  perideal_tests::check(fields_own, "each frame's fields in its own file");
  perideal_tests::check(resolve, "every XDMF reference resolves");
  bool stored_once = true;
  for (unsigned int f = 0; f < 7; ++f)
    stored_once = stored_once &&
                  has_nodes(directory + "/pd_fields-0000" + std::to_string(f) +
                            ".h5") == (f == 0 || f == 3 || f == 6);
  perideal_tests::check(stored_once, "nodes stored only in frames 0, 3, 6");
  return 0;
}
