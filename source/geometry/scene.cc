#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/geometry/scene.h>

#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>

#include <cmath>
#include <fstream>
#include <set>
#include <string>

namespace perideal
{
  namespace Geometry
  {
    void
    Scene::declare_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Anything;
      using dealii::Patterns::Integer;
      using dealii::Patterns::Selection;
      const Scene defaults;
      prm.enter_subsection("Geometry");
      prm.declare_entry("Mesh source",
                        defaults.mesh_source,
                        Selection("box|file"),
                        "Where the body comes from: a subdivided box or a "
                        "mesh file read with deal.II's GridIn.");
      prm.declare_entry("Mesh file",
                        defaults.mesh_file,
                        Anything(),
                        "Mesh file (.msh, .inp, .ucd, .vtk) when Mesh source "
                        "= file; a relative path is taken from the directory "
                        "the program runs in.");
      prm.declare_entry("Box lower corner",
                        Base::to_string(defaults.lower_corner),
                        Anything(),
                        "Lower corner x, y, z of the box [m].");
      prm.declare_entry("Box upper corner",
                        Base::to_string(defaults.upper_corner),
                        Anything(),
                        "Upper corner x, y, z of the box [m].");
      prm.declare_entry("Subdivisions",
                        std::to_string(defaults.subdivisions[0]) + ", " +
                          std::to_string(defaults.subdivisions[1]) + ", " +
                          std::to_string(defaults.subdivisions[2]),
                        Anything(),
                        "Number of cells along x, y, z of the box. A "
                        "peridynamic node sits at each cell centre.");
      prm.declare_entry("Notches",
                        Base::to_string(defaults.notches),
                        Anything(),
                        "Boxes removed from the body, separated by ';', each "
                        "x0,y0,z0,x1,y1,z1 [m]: every cell whose centre lies "
                        "inside one is removed, and no peridynamic bond "
                        "crosses one. A gap that is already in a mesh file "
                        "is not seen by the bonds: declare a box over it "
                        "here too, or bonds longer than the gap is wide "
                        "bridge it.");
      prm.declare_entry("Global refinements",
                        std::to_string(defaults.n_global_refinements),
                        Integer(0, 8),
                        "Uniform refinements of the mesh after the notches "
                        "are cut.");
      prm.leave_subsection();
    }



    void
    Scene::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Geometry");
      mesh_source  = prm.get("Mesh source");
      mesh_file    = prm.get("Mesh file");
      lower_corner = Base::parse_point(prm.get("Box lower corner"),
                                       "Geometry/Box lower corner");
      upper_corner = Base::parse_point(prm.get("Box upper corner"),
                                       "Geometry/Box upper corner");
      const std::vector<double> n = Base::parse_doubles(prm.get("Subdivisions"),
                                                        "Geometry/Subdivisions",
                                                        3);
      subdivisions.resize(3);
      for (unsigned int d = 0; d < 3; ++d)
        {
          require(n[d] >= 1 && n[d] == std::floor(n[d]) && n[d] < 1e5,
                  "Geometry/Subdivisions",
                  "each entry must be a whole number between 1 and 99999");
          subdivisions[d] = static_cast<unsigned int>(n[d]);
          require(upper_corner[d] > lower_corner[d],
                  "Geometry/Box upper corner",
                  "must exceed Box lower corner in every coordinate");
        }
      notches = Base::parse_boxes(prm.get("Notches"), "Geometry/Notches");
      n_global_refinements = prm.get_integer("Global refinements");
      if (mesh_source == "file")
        {
          require(!mesh_file.empty(),
                  "Geometry/Mesh file",
                  "must name a file when Mesh source = file");
          std::ifstream in(mesh_file);
          require(static_cast<bool>(in),
                  "Geometry/Mesh file",
                  "cannot open '" + mesh_file + "'");
        }
      prm.leave_subsection();
    }



    void
    Scene::set_box(const dealii::Point<3>                    &lower,
                   const dealii::Point<3>                    &upper,
                   const std::vector<unsigned int>           &n,
                   const std::vector<dealii::BoundingBox<3>> &notch_boxes)
    {
      mesh_source  = "box";
      lower_corner = lower;
      upper_corner = upper;
      subdivisions = n;
      notches      = notch_boxes;
    }



    void
    Scene::create_coarse_mesh(dealii::Triangulation<3> &tria) const
    {
      dealii::Triangulation<3> full;
      if (mesh_source == "box")
        dealii::GridGenerator::subdivided_hyper_rectangle(full,
                                                          subdivisions,
                                                          lower_corner,
                                                          upper_corner);
      else
        {
          dealii::GridIn<3> grid_in(full);
          try
            {
              grid_in.read(mesh_file);
            }
          catch (const dealii::ExceptionBase &e)
            {
              std::ostringstream info;
              e.print_info(info);
              throw InputError("Geometry/Mesh file",
                               "cannot read '" + mesh_file +
                                 "' as a mesh: " + info.str());
            }
          catch (const std::exception &e)
            {
              throw InputError("Geometry/Mesh file",
                               "cannot read '" + mesh_file +
                                 "' as a mesh: " + e.what());
            }
        }

      std::set<dealii::Triangulation<3>::active_cell_iterator> removed;
      for (const auto &cell : full.active_cell_iterators())
        for (const auto &box : notches)
          if (box.point_inside(cell->center()))
            removed.insert(cell);
      require(removed.size() < full.n_active_cells(),
              "Geometry/Notches",
              "the notches remove every cell of the body");
      if (removed.empty())
        tria.copy_triangulation(full);
      else
        dealii::GridGenerator::create_triangulation_with_removed_cells(full,
                                                                       removed,
                                                                       tria);

      for (const auto &cell : tria.active_cell_iterators())
        cell->set_material_id(static_cast<dealii::types::material_id>(zone));

      // A box gets GridGenerator's colorize numbering of its faces (2d on
      // the lower, 2d + 1 on the upper face normal to axis d), notch faces
      // get 6; refinement inherits them. A mesh file keeps its own ids.
      if (mesh_source == "box")
        {
          const double tol = 1e-8 * (upper_corner - lower_corner).norm();
          for (const auto &cell : tria.active_cell_iterators())
            for (const unsigned int f : cell->face_indices())
              if (cell->face(f)->at_boundary())
                {
                  const dealii::Point<3>     c  = cell->face(f)->center();
                  dealii::types::boundary_id id = notch_boundary_id;
                  for (unsigned int d = 0; d < 3; ++d)
                    if (std::abs(c[d] - lower_corner[d]) < tol)
                      id = 2 * d;
                    else if (std::abs(c[d] - upper_corner[d]) < tol)
                      id = 2 * d + 1;
                  cell->face(f)->set_boundary_id(id);
                }
        }
    }



    template <typename TriangulationType>
    void
    Scene::create_triangulation(TriangulationType &tria) const
    {
      dealii::Triangulation<3> coarse;
      create_coarse_mesh(coarse);
      tria.copy_triangulation(coarse);
      if (n_global_refinements > 0)
        tria.refine_global(n_global_refinements);
    }

    template void
    Scene::create_triangulation(dealii::Triangulation<3> &) const;
    template void
    Scene::create_triangulation(
      dealii::parallel::distributed::Triangulation<3> &) const;
  } // namespace Geometry
} // namespace perideal
