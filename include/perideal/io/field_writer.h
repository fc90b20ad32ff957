#ifndef perideal_io_field_writer_h
#define perideal_io_field_writer_h

#include <perideal/base/binary_archive.h>
#include <perideal/base/huge_pages.h>
#include <perideal/time_integration/field_frame.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace perideal
{
  namespace IO
  {
    namespace internal
    {
      /** A frame's staging storage, kept from frame to frame: fresh pages
       * cost a fault each, a large part of writing a frame. */
      struct WriteBuffers
      {
        std::vector<float>         points;
        std::vector<std::int32_t>  offsets;
        std::vector<std::uint8_t>  types;
        std::vector<std::uint32_t> cells;
        /** One component of a tensor field (VTU pieces hold scalars). */
        std::vector<float> component;
      };
    } // namespace internal

    /**
     * Whether an HDF5 file failed to be written or closed. HDF5 cannot
     * recover from that: its shutdown (at MPI_Finalize) would crash, so a
     * process that stops on such an error ends without it.
     */
    bool
    hdf5_left_open();

    /**
     * The field series of one region, for ParaView: per frame a VTU piece
     * from every process that holds part of the region with a .pvtu record
     * naming the pieces, listed in a PVD series; and an HDF5 file written
     * by all processes together (parallel HDF5, each its own rows) with an
     * XDMF series. No field data travels between processes.
     *
     * Both a point cloud (peridynamic nodes, vertex cells) and a mesh
     * (finite elements: points and hexahedra) are written in one pass,
     * without compression:
     * raw binary VTU pieces (Float32 points and values, Int32 cells) and
     * HDF5 datasets "nodes" (N x 3 doubles), "cells" (global point
     * indices, one or eight per cell) and one N x 1 or N x 3 Float32
     * dataset per field, rows in the order of the processes.
     *
     * As with deal.II's mesh and solution files, the HDF5 nodes and cells
     * are written only when the geometry changes: a frame's XDMF grid
     * names the file that holds them (the first frame's, for a geometry
     * that never changes), and its own file holds the fields. VTU pieces
     * stay self-contained.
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

      /** Checkpoint: the frames so far and the series' records. */
      void
      save_state(Base::ArchiveWriter &out) const;
      /** Restart: continue the series after the checkpoint's frames; the
       * records are rewritten without the frames written after it. */
      void
      load_state(Base::ArchiveReader &in);

    private:
      /** What the writers of one frame need to know of every process's
       * share, from one collective call (census()). */
      struct FrameCensus
      {
        /** Points and cells of all processes. */
        std::uint64_t n_points = 0, n_cells = 0;
        /** This process's first point and cell in the HDF5 file. */
        std::uint64_t point_offset = 0, cell_offset = 0;
        /** Bytes of all processes' VTU pieces, and of the largest. */
        double pieces = 0, largest_piece = 0;
        /** Whether every process holds as many arrays. */
        bool same_arrays = true;
      };

      /** The census of a frame of @p arrays on @p geometry (collective). */
      FrameCensus
      census(const TimeIntegration::FieldGeometry           &geometry,
             const std::vector<TimeIntegration::FieldArray> &arrays) const;

      /** This process's VTU piece and rows of the HDF5 file of frame
       * @p stem (the @p arrays of @p values on @p geometry), then the
       * records (collective). */
      void
      write_parts(
        const std::shared_ptr<const TimeIntegration::FieldGeometry> &geometry,
        const std::vector<TimeIntegration::FieldArray>              &arrays,
        const Base::HugePageVector<float>                           &values,
        const double                                                 time,
        const std::string                                           &stem);

      /** This process's rows of the HDF5 file of frame @p stem (with the
       * geometry if @p with_geometry), then the XDMF series (collective;
       * the other arguments as for write_parts(), @p census the frame's). */
      void
      write_hdf5_part(
        const std::shared_ptr<const TimeIntegration::FieldGeometry> &geometry,
        const std::vector<TimeIntegration::FieldArray>              &arrays,
        const Base::HugePageVector<float>                           &values,
        const double                                                 time,
        const std::string                                           &stem,
        const bool         with_geometry,
        const FrameCensus &census);

      /** Throws if the files of frame @p stem, all processes' VTU pieces
       * and the HDF5 file (with the geometry if @p hdf5_geometry), do not
       * fit in the output directory (collective), before any is begun. */
      void
      check_room(const TimeIntegration::FieldGeometry           &geometry,
                 const std::vector<TimeIntegration::FieldArray> &arrays,
                 const std::string                              &stem,
                 const bool                                      hdf5_geometry,
                 const FrameCensus                              &census) const;

      /** Whether the HDF5 file named by hdf5_geometry_file holds
       * @p geometry on every process (collective). */
      bool
      hdf5_has_geometry(
        const std::shared_ptr<const TimeIntegration::FieldGeometry> &geometry);

      /** After every process wrote its piece of frame @p stem (or none if
       * @p has_piece is false): the .pvtu record listing @p arrays and the
       * .pvd series, by rank 0 (collective). */
      void
      publish_vtu(const std::string                              &stem,
                  const double                                    time,
                  const bool                                      has_piece,
                  const std::vector<TimeIntegration::FieldArray> &arrays);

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
      /** Where the .xdmf file's footer starts, and how many grids the
       * file holds (write_xdmf() appends the others in place). */
      mutable std::uint64_t xdmf_footer_at     = 0;
      mutable std::size_t   xdmf_grids_written = 0;
      /** The same for the .pvd record. */
      std::uint64_t pvd_footer_at = 0;
      std::size_t   pvd_written   = 0;
      /** The HDF5 file with the nodes and cells of the latest frames, the
       * digest of that geometry (see geometry_digest()) and the latest
       * geometry written. */
      std::string   hdf5_geometry_file;
      std::uint64_t hdf5_geometry_digest = 0;
      std::weak_ptr<const TimeIntegration::FieldGeometry> hdf5_geometry;
      internal::WriteBuffers                              buffers;
    };
  } // namespace IO
} // namespace perideal

#endif
