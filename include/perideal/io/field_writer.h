#ifndef perideal_io_field_writer_h
#define perideal_io_field_writer_h

#include <perideal/time_integration/region.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>

#include <string>
#include <utility>
#include <vector>

namespace perideal
{
  namespace IO
  {
    /**
     * The field series of one region: a VTU file per frame with a PVD
     * series and an HDF5 file per frame with an XDMF series, for ParaView.
     * A point cloud (peridynamic nodes) is gathered to rank 0 in rank
     * order and written there; a mesh (finite elements) is written by all
     * ranks into one file per frame. Every file is written under a
     * temporary name and renamed once complete; the series files are
     * rewritten after each frame.
     */
    class FieldWriter
    {
    public:
      /** Files go to @p directory and are named @p base_name-NNNNN.*. */
      FieldWriter(const std::string &directory,
                  const std::string &base_name,
                  const bool         vtu,
                  const bool         hdf5,
                  const MPI_Comm     comm);

      /** Write @p frame at @p time (collective). */
      void
      write(const TimeIntegration::FieldFrame &frame, const double time);

    private:
      /** Write one frame through @p data on the processes of @p comm. */
      template <int dim>
      void
      write_frame(const dealii::DataOutInterface<dim, 3> &data,
                  const double                            time,
                  const MPI_Comm                          comm,
                  const bool                              merge_vertices);

      std::string                                 directory, base_name;
      bool                                        vtu, hdf5;
      MPI_Comm                                    comm;
      unsigned int                                n_frames = 0;
      std::vector<std::pair<double, std::string>> vtu_series;
      std::vector<dealii::XDMFEntry>              xdmf_series;
    };
  } // namespace IO
} // namespace perideal

#endif
