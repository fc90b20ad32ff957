#ifndef perideal_geometry_scene_h
#define perideal_geometry_scene_h

#include <perideal/geometry/zone.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/tria.h>

#include <string>
#include <vector>

namespace perideal
{
  namespace Geometry
  {
    /**
     * The body: a subdivided box or a mesh file, with any number of boxes
     * (notches) removed. One description serves the peridynamic side (one
     * node per cell) and the finite element side (the mesh itself). Every
     * cell carries its zone (Zone) as its material id, and the boundary
     * faces of a box carry the ids 0 ... 5 (2d and 2d + 1 on the lower and
     * upper face normal to axis d) and notch_boundary_id on notch faces.
     *
     * Parameters live in the subsection "Geometry".
     */
    class Scene
    {
    public:
      /** Declare the "Geometry" subsection. */
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /** Read and check the "Geometry" subsection. */
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /**
       * Fill @p tria (empty on entry) with the scene's mesh: the box or the
       * mesh file, minus the cells whose centres lie in a notch, refined
       * globally as requested.
       */
      template <typename TriangulationType>
      void
      create_triangulation(TriangulationType &tria) const;

      /** Set the box directly (used by tests and benchmarks). */
      void
      set_box(const dealii::Point<3>                    &lower,
              const dealii::Point<3>                    &upper,
              const std::vector<unsigned int>           &subdivisions,
              const std::vector<dealii::BoundingBox<3>> &notches = {});

      /** The boundary id of the faces a notch leaves in a box. */
      static constexpr dealii::types::boundary_id notch_boundary_id = 6;

      /** Put every cell in @p zone (pd unless set). */
      void
      set_zone(const Zone zone)
      {
        this->zone = zone;
      }

      /** The zone of every cell. */
      Zone
      get_zone() const
      {
        return zone;
      }

      /** Boxes removed from the body. */
      const std::vector<dealii::BoundingBox<3>> &
      get_notches() const
      {
        return notches;
      }

      /** Whether the body is a box (not a mesh file). */
      bool
      is_box() const
      {
        return mesh_source == "box";
      }

      /** The box's corners (if is_box()). */
      dealii::BoundingBox<3>
      get_box() const
      {
        return dealii::BoundingBox<3>(
          std::make_pair(lower_corner, upper_corner));
      }

      /** The box's subdivisions and the global refinements after them. */
      const std::vector<unsigned int> &
      get_subdivisions() const
      {
        return subdivisions;
      }
      unsigned int
      get_global_refinements() const
      {
        return n_global_refinements;
      }

      /**
       * What the set-up checks need to know of the body before any mesh or
       * node list of the whole body exists: for a box it comes from the
       * lattice arithmetic (so that a scene too large to build can still be
       * described), for a mesh file from its coarse mesh.
       */
      struct Extent
      {
        /** The body's bounding box [m]. */
        dealii::BoundingBox<3> box;
        /** Active cells after notches and refinement: the peridynamic nodes
         * of the whole body (exact for a box whose notches do not overlap;
         * a double, since a box may describe more than 2^32 cells). */
        double n_cells = 0;
        /** The smallest cell's volume [m^3]: the lattice spacing is its
         * cube root. */
        double cell_volume = 0;
        /** Vertices of the whole mesh (finite element vertices). */
        double n_vertices = 0;
        /** Cell centres (node positions) and vertices of the body, a few
         * along each axis (at most a few hundred): where the set-up checks
         * evaluate the initial and boundary condition functions. */
        std::vector<dealii::Point<3>> points;
      };

      /** The extent of the scene (reads the mesh file if there is one). */
      Extent
      extent() const;

      /** What the mesh file's reading found worth a warning (a seam of
       * coincident vertices), once a mesh was made from it. */
      const std::vector<std::string> &
      warnings() const
      {
        return mesh_warnings;
      }

    private:
      /** Whether @p notch holds the centre of a cell of the box's
       * Subdivisions (before any refinement). */
      bool
      removes_a_cell(const dealii::BoundingBox<3> &notch) const;

      /** Serial coarse mesh with the notches removed, before refinement. */
      void
      create_coarse_mesh(dealii::Triangulation<3> &tria) const;

      std::string mesh_source = "box";
      std::string mesh_file;
      /** The reader of the mesh file: from its extension (any case), an
       * .inp file whose first statement starts with '*' is Abaqus's. */
      dealii::GridIn<3>::Format mesh_format  = dealii::GridIn<3>::Default;
      dealii::Point<3>          lower_corner = dealii::Point<3>(0, 0, 0);
      dealii::Point<3>          upper_corner = dealii::Point<3>(1, 1, 1);
      std::vector<unsigned int> subdivisions = {1, 1, 1};
      std::vector<dealii::BoundingBox<3>> notches;
      unsigned int                        n_global_refinements = 0;
      Zone                                zone                 = Zone::pd;
      /** Filled by create_coarse_mesh(), which every mesh goes through:
       * the scene's description stays const. */
      mutable std::vector<std::string> mesh_warnings;
    };
  } // namespace Geometry
} // namespace perideal

#endif
