// Throughput of the field output: one peridynamic field frame (VTU pieces
// with a .pvtu record, and parallel HDF5 with its XDMF entry) of the
// velocity-gradient bar (prm/velocity_gradient_bar.prm, cells of 2.566 mm)
// made larger, about a million nodes, after the forces at t = 0.
// Prints per frame the seconds to build the frame from the state, to write
// it through IO::FieldWriter, and the megabytes written; for comparison
// the same cloud through deal.II's writers (write_vtu_in_parallel into one
// file, write_vtu per process, write_hdf5_parallel). Scratch files go to a
// temporary directory that is removed at the end.
// Usage: [mpirun -np P] output_throughput [nx ny nz] [frames]
// (default 250 63 63, about 992,000 nodes; 3 frames).

#include <perideal/app/application.h>
#include <perideal/io/field_writer.h>
#include <perideal/pd/pd_region.h>
#include <perideal/time_integration/integrator.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace dealii;
using namespace perideal;

namespace
{
  /** Bytes of the files in @p directory whose names start with @p stem. */
  double
  bytes_of(const std::string &directory, const std::string &stem)
  {
    double bytes = 0;
    for (const auto &entry : std::filesystem::directory_iterator(directory))
      if (entry.path().filename().string().rfind(stem, 0) == 0)
        bytes += entry.file_size();
    return bytes;
  }

  /** The frame as zero-dimensional patches, for deal.II's writers. */
  class Cloud : public DataOutInterface<0, 3>
  {
  public:
    explicit Cloud(const TimeIntegration::FieldFrame &frame)
      : names(frame.names)
    {
      const unsigned int n = names.size();
      patches.resize(frame.geometry->points.size());
      for (unsigned int i = 0; i < patches.size(); ++i)
        {
          patches[i].vertices[0]          = frame.geometry->points[i];
          patches[i].patch_index          = i;
          patches[i].points_are_available = false;
          patches[i].data.reinit(n, 1);
          for (unsigned int c = 0; c < n; ++c)
            patches[i].data(c, 0) = frame.at(i, c);
        }
    }

  private:
    const std::vector<DataOutBase::Patch<0, 3>> &
    get_patches() const override
    {
      return patches;
    }
    std::vector<std::string>
    get_dataset_names() const override
    {
      return names;
    }
    std::vector<DataOutBase::Patch<0, 3>> patches;
    std::vector<std::string>              names;
  };
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  const bool         root = Utilities::MPI::this_mpi_process(comm) == 0;
  const unsigned int n[3] = {argc > 3 ? unsigned(std::stoi(argv[1])) : 250u,
                             argc > 3 ? unsigned(std::stoi(argv[2])) : 63u,
                             argc > 3 ? unsigned(std::stoi(argv[3])) : 63u};
  const std::string subdivisions = std::to_string(n[0]) + ", " +
                                   std::to_string(n[1]) + ", " +
                                   std::to_string(n[2]);
  const unsigned int n_frames = argc > 4 ? std::stoi(argv[4]) : 3;

  // A scratch directory, known to all processes.
  std::string directory;
  if (root)
    {
      std::string pattern =
        (std::filesystem::temp_directory_path() / "perideal_output_XXXXXX")
          .string();
      if (mkdtemp(pattern.data()) == nullptr)
        {
          std::cerr << "cannot create a temporary directory\n";
          MPI_Abort(comm, 1);
        }
      directory = pattern;
    }
  directory = Utilities::MPI::broadcast(comm, directory, 0);

  ParameterHandler prm;
  App::declare_all_parameters(prm);
  App::read_parameter_file(prm,
                           std::string(PERIDEAL_SOURCE_DIR) +
                             "/prm/velocity_gradient_bar.prm");
  // The bar's cells of 2.566 mm, more of them: a node layer stays at
  // x = 0 (the fixed end).
  const double h = 2.566e-3;
  prm.enter_subsection("Geometry");
  prm.set("Subdivisions", subdivisions);
  prm.set("Box upper corner",
          std::to_string(n[0] * h - h / 2) + ", " + std::to_string(n[1] * h) +
            ", " + std::to_string(n[2] * h));
  prm.leave_subsection();
  prm.enter_subsection("Probes");
  prm.set("Points", "0, 0, 0");
  prm.leave_subsection();
  prm.enter_subsection("Output");
  prm.set("Directory", directory);
  prm.leave_subsection();

  Timer              setup_clock;
  std::ostringstream sink;
  TimerOutput        timer(sink, TimerOutput::never, TimerOutput::wall_times);
  PD::PeridynamicRegion       region(prm, timer, comm);
  TimeIntegration::Integrator integrator({&region}, comm);
  integrator.initialize(5e-8);
  const double setup_seconds = setup_clock.wall_time();
  const auto   n_nodes       = region.get_model().get_nodes().n_global;

  IO::FieldWriter             writer(directory, "pd_fields", true, true, comm);
  double                      build = 0, write = 0, best_write = 1e300;
  TimeIntegration::FieldFrame frame;
  for (unsigned int f = 0; f < n_frames; ++f)
    {
      MPI_Barrier(comm);
      Timer clock;
      region.field_frame(frame);
      MPI_Barrier(comm);
      build += clock.wall_time();
      clock.restart();
      writer.write(frame, f * 1e-6);
      MPI_Barrier(comm);
      const double seconds = clock.wall_time();
      write += seconds;
      best_write = std::min(best_write, seconds);
    }
  const double bytes_vtu = root ? bytes_of(directory, "pd_fields-00000.") -
                                    bytes_of(directory, "pd_fields-00000.h5") :
                                  0;
  const double bytes_h5  = root ? bytes_of(directory, "pd_fields-00000.h5") : 0;
  // Later frames' HDF5 files hold the fields only (the geometry is the
  // first frame's).
  const double bytes_h5_later =
    root && n_frames > 1 ? bytes_of(directory, "pd_fields-00001.h5") : 0;

  // deal.II's writers on the same cloud (no gather: each process its part).
  Cloud                 cloud(frame);
  DataOutBase::VtkFlags flags;
  flags.compression_level = DataOutBase::VtkFlags::best_speed;
  cloud.set_flags(flags);
  MPI_Barrier(comm);
  Timer clock;
  cloud.write_vtu_in_parallel(directory + "/dealii_single.vtu", comm);
  MPI_Barrier(comm);
  const double single_vtu = clock.wall_time();
  clock.restart();
  {
    std::ofstream out(directory + "/dealii_piece." +
                      std::to_string(Utilities::MPI::this_mpi_process(comm)) +
                      ".vtu");
    cloud.write_vtu(out);
  }
  MPI_Barrier(comm);
  const double pieces_vtu = clock.wall_time();
  clock.restart();
  {
    DataOutBase::DataOutFilter filter(
      DataOutBase::DataOutFilterFlags(false, false));
    cloud.write_filtered_data(filter);
    cloud.write_hdf5_parallel(filter, directory + "/dealii.h5", comm);
  }
  MPI_Barrier(comm);
  const double dealii_h5 = clock.wall_time();
  const double bytes_single =
    root ? bytes_of(directory, "dealii_single.vtu") : 0;
  const double bytes_pieces = root ? bytes_of(directory, "dealii_piece.") : 0;
  const double bytes_dealii_h5 = root ? bytes_of(directory, "dealii.h5") : 0;

  if (root)
    {
      std::cout << "processes " << Utilities::MPI::n_mpi_processes(comm) << ", "
                << n_nodes << " nodes (subdivisions " << subdivisions
                << "), set-up " << setup_seconds << " s, " << n_frames
                << " frames\n"
                << "  build a frame from the state   " << build / n_frames
                << " s\n"
                << "  write a frame (VTU + HDF5)     " << write / n_frames
                << " s mean, " << best_write << " s best\n"
                << "  written in the first frame     "
                << (bytes_vtu + bytes_h5) / 1e6 << " MB (VTU pieces + pvtu "
                << bytes_vtu / 1e6 << " MB, HDF5 with the geometry "
                << bytes_h5 / 1e6 << " MB)\n"
                << "  written in a later frame       "
                << (bytes_vtu + bytes_h5_later) / 1e6 << " MB (HDF5 "
                << bytes_h5_later / 1e6 << " MB)\n"
                << "  deal.II write_vtu_in_parallel  " << single_vtu << " s, "
                << bytes_single / 1e6 << " MB (one file, zlib best_speed)\n"
                << "  deal.II write_vtu per process  " << pieces_vtu << " s, "
                << bytes_pieces / 1e6 << " MB\n"
                << "  deal.II write_hdf5_parallel    " << dealii_h5 << " s, "
                << bytes_dealii_h5 / 1e6 << " MB (filter included)"
                << std::endl;
      std::filesystem::remove_all(directory);
    }
}
