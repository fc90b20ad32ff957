#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/geometry/scene.h>

#include <deal.II/base/utilities.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>

namespace perideal
{
  namespace Geometry
  {
    namespace
    {
      /**
       * The GridIn format of @p file (open as @p in) from its extension,
       * in any case. deal.II reads .inp as UCD; Abaqus writes .inp too,
       * with keyword lines starting with '*' where UCD has numbers.
       */
      dealii::GridIn<3>::Format
      mesh_file_format(const std::string &file, std::istream &in)
      {
        std::string extension = std::filesystem::path(file).extension();
        if (!extension.empty())
          extension.erase(0, 1);
        std::transform(extension.begin(),
                       extension.end(),
                       extension.begin(),
                       [](const unsigned char c) { return std::tolower(c); });
        dealii::GridIn<3>::Format format = dealii::GridIn<3>::Default;
        try
          {
            format = dealii::GridIn<3>::parse_format(extension);
          }
        catch (...)
          {
            throw InputError(
              "Geometry/Mesh file",
              "'" + file + "': " +
                (extension.empty() ? "a file name without an extension" :
                                     "the extension '." + extension + "'") +
                " names no mesh format PeriDeal reads; allowed: .msh "
                "(Gmsh), .inp or .ucd (UCD or Abaqus), .vtk, .vtu, .unv, "
                ".dbmesh, .xda, .dat (Tecplot)");
          }
        if (format == dealii::GridIn<3>::ucd)
          {
            std::string line;
            while (std::getline(in, line))
              {
                const std::string text = dealii::Utilities::trim(line);
                if (text.empty() || text[0] == '#')
                  continue;
                if (text[0] == '*')
                  format = dealii::GridIn<3>::abaqus;
                break;
              }
          }
        return format;
      }

      /**
       * Every cell of a mesh file has a positive volume, and a hexahedron
       * a positive Jacobian at each vertex (the volume spanned by its three
       * edges there, in deal.II's vertex order): a flat, collapsed, twisted
       * (self-intersecting) or inverted cell would give a node a wrong or
       * zero volume, the finite elements a zero time step.
       */
      void
      check_cells(const dealii::Triangulation<3> &tria, const std::string &file)
      {
        unsigned int index = 0;
        for (const auto &cell : tria.active_cell_iterators())
          {
            const double scale = std::pow(cell->diameter(), 3);
            double       worst = cell->measure();
            if (cell->reference_cell().is_hyper_cube())
              for (unsigned int v = 0; v < 8; ++v)
                {
                  dealii::Tensor<1, 3> edge[3];
                  for (unsigned int d = 0; d < 3; ++d)
                    {
                      const unsigned int bit = 1u << d;
                      edge[d] = (cell->vertex(v ^ bit) - cell->vertex(v)) *
                                ((v & bit) ? -1. : 1.);
                    }
                  worst = std::min(worst,
                                   edge[0] * dealii::cross_product_3d(edge[1],
                                                                      edge[2]));
                }
            std::ostringstream where;
            where << cell->center();
            require(worst > 1e-12 * scale,
                    "Geometry/Mesh file",
                    "cell " + std::to_string(index) + " of '" + file +
                      "' (centre " + where.str() +
                      ") is flat, collapsed, twisted or inverted: its volume "
                      "or the volume spanned by its edges at a vertex is " +
                      Base::to_string(worst) + " m^3, not positive");
            ++index;
          }
      }



      /**
       * The warning for the vertices of @p tria that lie on another vertex
       * (to 1e-6 of the shortest edge), or "" if there are none. Where a
       * mesh generator did not merge the vertices of two volumes that
       * touch, the cells on the two sides share no vertex: the finite
       * elements see two bodies, the peridynamic bonds one.
       */
      std::string
      seam_warning(const dealii::Triangulation<3> &tria,
                   const std::string              &file)
      {
        double h = std::numeric_limits<double>::max();
        for (const auto &cell : tria.active_cell_iterators())
          h = std::min(h, cell->minimum_vertex_distance());
        const double tolerance = 1e-6 * h;
        // Coordinates in units of the tolerance, sorted: coincident
        // vertices are neighbours in the order (two that a rounding
        // boundary separates are missed, which a warning can afford).
        const std::vector<dealii::Point<3>> &vertices = tria.get_vertices();
        const std::vector<bool>             &used = tria.get_used_vertices();
        using Key                                 = std::array<long long, 3>;
        std::vector<std::pair<Key, unsigned int>> keys;
        for (unsigned int v = 0; v < vertices.size(); ++v)
          if (used[v])
            {
              Key key;
              for (unsigned int d = 0; d < 3; ++d)
                key[d] = std::llround(vertices[v][d] / tolerance);
              keys.emplace_back(key, v);
            }
        std::sort(keys.begin(), keys.end());
        unsigned int     n_on_another = 0;
        dealii::Point<3> first;
        for (std::size_t k = 1; k < keys.size(); ++k)
          if (keys[k].first == keys[k - 1].first)
            {
              if (n_on_another == 0)
                first = vertices[keys[k].second];
              ++n_on_another;
            }
        if (n_on_another == 0)
          return "";
        std::ostringstream msg;
        msg << "Geometry/Mesh file: '" << file << "' has " << n_on_another
            << " vertices that lie on another vertex (the first at (" << first
            << ")): the cells on either side of that seam share no vertex. "
               "The finite elements treat the two sides as separate bodies "
               "that only touch, while peridynamic bonds cross the seam "
               "unless a notch box covers it (Geometry/Notches). If the body "
               "is one piece, merge the duplicate vertices (in Gmsh: "
               "Coherence).";
        return msg.str();
      }
    } // namespace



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
                        "Mesh file when Mesh source = file: .msh (Gmsh), "
                        ".inp or .ucd (UCD, or Abaqus if its first line "
                        "starts with '*'), .vtk, .vtu, .unv, .dbmesh, .xda, "
                        ".dat (Tecplot), in any case. Finite elements need "
                        "hexahedra. A relative path is taken from the "
                        "directory the program runs in.");
      prm.declare_entry("Box lower corner",
                        Base::to_string(defaults.lower_corner),
                        Anything(),
                        "Lower corner x, y, z of the box [m].");
      prm.declare_entry("Box upper corner",
                        Base::to_string(defaults.upper_corner),
                        Anything(),
                        "Upper corner x, y, z of the box [m]; every side "
                        "between 1e-9 m and 1e6 m.");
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
          // Beyond these a cell's volume (h^3) under- or overflows, and no
          // solid mechanics scene is so small or large: a slip of units.
          require(upper_corner[d] - lower_corner[d] >= 1e-9 &&
                    upper_corner[d] - lower_corner[d] <= 1e6,
                  "Geometry/Box upper corner",
                  "the box must measure between 1e-9 m and 1e6 m along "
                  "every axis");
        }
      notches = Base::parse_boxes(prm.get("Notches"), "Geometry/Notches");
      n_global_refinements = prm.get_integer("Global refinements");
      if (mesh_source == "box")
        for (unsigned int k = 0; k < notches.size(); ++k)
          require(removes_a_cell(notches[k]),
                  "Geometry/Notches",
                  "notch " + std::to_string(k + 1) +
                    " holds the centre of no cell of the box, so it would "
                    "remove nothing (a notch removes the cells of the "
                    "Subdivisions whose centre lies in it)");
      if (mesh_source == "file")
        {
          require(!mesh_file.empty(),
                  "Geometry/Mesh file",
                  "must name a file when Mesh source = file");
          std::ifstream in(mesh_file);
          require(static_cast<bool>(in) &&
                    !std::filesystem::is_directory(mesh_file),
                  "Geometry/Mesh file",
                  "cannot open '" + mesh_file + "'");
          mesh_format = mesh_file_format(mesh_file, in);
        }
      prm.leave_subsection();
    }



    bool
    Scene::removes_a_cell(const dealii::BoundingBox<3> &notch) const
    {
      // Along each axis, some cell centre lo + (i + 1/2) h within the
      // notch's extent (as BoundingBox::point_inside(), to 1e-10).
      for (unsigned int d = 0; d < 3; ++d)
        {
          const double h =
            (upper_corner[d] - lower_corner[d]) / subdivisions[d];
          const double slack =
            1e-10 * (notch.upper_bound(d) - notch.lower_bound(d));
          const double first = std::ceil(
            (notch.lower_bound(d) - slack - lower_corner[d]) / h - 0.5);
          const double last = std::floor(
            (notch.upper_bound(d) + slack - lower_corner[d]) / h - 0.5);
          if (std::max(first, 0.) > std::min(last, subdivisions[d] - 1.))
            return false;
        }
      return true;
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
              grid_in.read(mesh_file, mesh_format);
            }
          catch (const dealii::ExceptionBase &e)
            {
              std::ostringstream info;
              e.print_info(info);
              // GridIn's message spans several lines: one line per error.
              // It quotes what it failed to read: the bytes of a binary
              // file are shown as '?', and at most 300 characters.
              std::string text;
              for (const char c : info.str())
                if (!std::isspace(static_cast<unsigned char>(c)))
                  text += std::isprint(static_cast<unsigned char>(c)) ? c : '?';
                else if (!text.empty() && text.back() != ' ')
                  text += ' ';
              if (text.size() > 300)
                text = text.substr(0, 300) + " ...";
              throw InputError("Geometry/Mesh file",
                               "cannot read '" + mesh_file + "' as a mesh: " +
                                 dealii::Utilities::trim(text));
            }
          catch (const std::exception &e)
            {
              throw InputError("Geometry/Mesh file",
                               "cannot read '" + mesh_file +
                                 "' as a mesh: " + e.what());
            }
          check_cells(full, mesh_file);
          mesh_warnings.clear();
          const std::string seam = seam_warning(full, mesh_file);
          if (!seam.empty())
            mesh_warnings.push_back(seam);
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



    namespace
    {
      /** A few indices in [0, n): both ends, the cells next to them and
       * the quarters, so that every face layer and the middle are seen. */
      std::vector<double>
      sample_indices(const double n)
      {
        std::vector<double> out;
        for (const double i : {0.,
                               1.,
                               std::floor(n / 4),
                               std::floor(n / 2),
                               std::floor(3 * n / 4),
                               n - 2,
                               n - 1})
          if (i >= 0 && i < n &&
              std::find(out.begin(), out.end(), i) == out.end())
            out.push_back(i);
        return out;
      }
    } // namespace



    Scene::Extent
    Scene::extent() const
    {
      Extent       e;
      const double refinement = std::pow(2., n_global_refinements);
      if (mesh_source == "box")
        {
          // Everything in doubles: a box may describe more cells than an
          // unsigned int counts.
          e.box = get_box();
          std::array<double, 3> n_coarse, h_coarse, n, h;
          e.n_cells     = 1;
          e.n_vertices  = 1;
          e.cell_volume = 1;
          for (unsigned int d = 0; d < 3; ++d)
            {
              n_coarse[d] = subdivisions[d];
              h_coarse[d] = (upper_corner[d] - lower_corner[d]) / n_coarse[d];
              n[d]        = n_coarse[d] * refinement;
              h[d]        = h_coarse[d] / refinement;
              e.n_cells *= n_coarse[d];
              e.n_vertices *= n[d] + 1;
              e.cell_volume *= h[d];
            }
          // create_coarse_mesh() removes the coarse cells whose centres lie
          // in a notch: count them axis by axis.
          const auto removed = [&](const dealii::Point<3> &centre) {
            for (const auto &notch : notches)
              if (notch.point_inside(centre))
                return true;
            return false;
          };
          for (const auto &notch : notches)
            {
              double count = 1;
              for (unsigned int d = 0; d < 3; ++d)
                {
                  const double first =
                    std::max(0.,
                             std::ceil(
                               (notch.lower_bound(d) - lower_corner[d]) /
                                 h_coarse[d] -
                               0.5));
                  const double last =
                    std::min(n_coarse[d] - 1,
                             std::floor(
                               (notch.upper_bound(d) - lower_corner[d]) /
                                 h_coarse[d] -
                               0.5));
                  count *= std::max(0., last - first + 1);
                }
              e.n_cells -= count;
            }
          e.n_cells = std::max(0., e.n_cells) * std::pow(refinement, 3);

          const auto coarse_centre = [&](const dealii::Point<3> &p) {
            dealii::Point<3> c;
            for (unsigned int d = 0; d < 3; ++d)
              c[d] =
                lower_corner[d] +
                (std::min(n_coarse[d] - 1,
                          std::floor((p[d] - lower_corner[d]) / h_coarse[d])) +
                 0.5) *
                  h_coarse[d];
            return c;
          };
          const std::array<std::vector<double>, 3> cells = {
            {sample_indices(n[0]), sample_indices(n[1]), sample_indices(n[2])}};
          for (const double i : cells[0])
            for (const double j : cells[1])
              for (const double k : cells[2])
                {
                  const std::array<double, 3> index = {{i, j, k}};
                  dealii::Point<3>            centre, vertex;
                  for (unsigned int d = 0; d < 3; ++d)
                    {
                      centre[d] = lower_corner[d] + (index[d] + 0.5) * h[d];
                      // The cell's upper vertex at the last index, its
                      // lower one elsewhere: the box's corners are in.
                      vertex[d] = index[d] == n[d] - 1 ?
                                    upper_corner[d] :
                                    lower_corner[d] + index[d] * h[d];
                    }
                  if (!removed(coarse_centre(centre)))
                    e.points.push_back(centre);
                  if (!removed(coarse_centre(vertex)))
                    e.points.push_back(vertex);
                }
          return e;
        }

      dealii::Triangulation<3> coarse;
      create_coarse_mesh(coarse);
      e.box           = dealii::GridTools::compute_bounding_box(coarse);
      const double r3 = std::pow(refinement, 3);
      e.n_cells       = coarse.n_active_cells() * r3;
      e.n_vertices    = coarse.n_used_vertices() * r3;
      e.cell_volume   = std::numeric_limits<double>::max();
      const unsigned int stride = std::max(1u, coarse.n_active_cells() / 300);
      unsigned int       c      = 0;
      for (const auto &cell : coarse.active_cell_iterators())
        {
          e.cell_volume = std::min(e.cell_volume, cell->measure() / r3);
          if (c++ % stride == 0)
            {
              e.points.push_back(cell->center());
              e.points.push_back(cell->vertex(0));
            }
        }
      return e;
    }



    template <typename TriangulationType>
    void
    Scene::create_triangulation(TriangulationType &tria) const
    {
      dealii::Triangulation<3> coarse;
      create_coarse_mesh(coarse);
      // p4est takes hexahedra only (and crashes on other cells).
      if (std::is_same_v<TriangulationType,
                         dealii::parallel::distributed::Triangulation<3>>)
        require(coarse.all_reference_cells_are_hyper_cube(),
                "Geometry/Mesh file",
                "'" + mesh_file +
                  "' holds tetrahedra, prisms or pyramids: the finite "
                  "elements take hexahedral meshes only (peridynamics "
                  "takes any cells)");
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
