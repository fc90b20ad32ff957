#ifndef perideal_io_field_writer_h
#define perideal_io_field_writer_h

#include <perideal/time_integration/region.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>

#include <functional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace perideal
{
  namespace IO
  {
    /**
     * The field series of one region, for ParaView: per frame a VTU piece
     * from every process that holds part of the region with a .pvtu record
     * naming the pieces, listed in a PVD series; and an HDF5 file written
     * by all processes together (parallel HDF5, each its own rows) with an
     * XDMF series. No field data travels between processes.
     *
     * A point cloud (peridynamic nodes) is written directly: raw binary
     * VTU pieces (Float32 values, vertex cells) and HDF5 datasets "nodes"
     * (N x 3 doubles), "cells" (N x 1) and one N x 1 or N x 3 Float32
     * dataset per field, rows in the order of the processes. A mesh
     * (finite elements) goes through deal.II's DataOut: zlib-compressed
     * VTU pieces and write_hdf5_parallel().
     *
     * Every file is written under a temporary name and renamed once
     * complete; a frame's records (.pvtu, the .pvd and .xdmf series) are
     * written by rank 0 only after every process has finished its part.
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
      /** The files of a point cloud frame. */
      void
      write_cloud(const TimeIntegration::FieldFrame &frame,
                  const double                       time,
                  const std::string                 &stem);

      /** The files of a mesh frame. */
      void
      write_mesh(dealii::DataOut<3> &data,
                 const double        time,
                 const std::string  &stem);

      /** After every process wrote its piece of frame @p stem (or none if
       * @p has_piece is false): the .pvtu record that @p record writes
       * for the list of pieces, and the .pvd series, by rank 0
       * (collective). */
      void
      publish_vtu(const std::string &stem,
                  const double       time,
                  const bool         has_piece,
                  const std::function<void(std::ostream &,
                                           const std::vector<std::string> &)>
                    &record);

      /** Rewrite the XDMF series on rank 0 (temporary name, rename). */
      void
      write_xdmf() const;

      std::string                                 directory, base_name;
      bool                                        vtu, hdf5;
      MPI_Comm                                    comm;
      unsigned int                                n_frames = 0;
      std::vector<std::pair<double, std::string>> vtu_series;
      /** The <Grid> element of every frame so far (rank 0). */
      std::vector<std::string> xdmf_grids;
    };
  } // namespace IO
} // namespace perideal

#endif
