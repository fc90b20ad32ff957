// Zone tags and boundary ids of the scene. Exact properties:
// - every cell carries the scene's zone as its material id (pd unless
//   set), refined cells inherit it, and so do the PD nodes made from the
//   cells; nodes_in_zone() of that zone lists every node, of another none;
// - the faces of a box carry the ids 2d (lower) and 2d + 1 (upper) normal
//   to axis d: on an nx x ny x nz box (refined once) the face counts are
//   4 ny nz at x, 4 nx nz at y, 4 nx ny at z; a notch leaves faces with
//   id 6, as many as the removed cells had faces towards the body.

#include <perideal/geometry/scene.h>
#include <perideal/pd/node_set.h>

#include <deal.II/grid/tria.h>

#include "tests.h"

#include <map>

using namespace dealii;
using namespace perideal;

int
main()
{
  perideal_tests::initlog();
  const std::string geometry =
    "subsection Geometry\n"
    " set Box lower corner = 0, 0, 0\n"
    " set Box upper corner = 0.006, 0.003, 0.002\n"
    " set Subdivisions = 6, 3, 2\n"
    " set Global refinements = 1\n"
    " set Notches = 0.0022, 0.002, -1, 0.0028, 1, 1\n"
    "end\n";
  ParameterHandler prm;
  perideal_tests::parse_from_string(prm, geometry);
  Geometry::Scene scene;
  scene.parse_parameters(prm);

  for (const Geometry::Zone zone :
       {Geometry::Zone::pd, Geometry::Zone::overlap, Geometry::Zone::fe})
    {
      if (zone != Geometry::Zone::pd)
        scene.set_zone(zone);
      Triangulation<3> tria;
      scene.create_triangulation(tria);
      bool cells = true;
      for (const auto &cell : tria.active_cell_iterators())
        cells =
          cells && cell->material_id() == static_cast<types::material_id>(zone);
      const PD::NodeSet    nodes = PD::create_nodes(tria);
      const Geometry::Zone other =
        zone == Geometry::Zone::fe ? Geometry::Zone::pd : Geometry::Zone::fe;
      perideal_tests::check(cells &&
                              PD::nodes_in_zone(nodes, zone).size() ==
                                nodes.n_owned &&
                              PD::nodes_in_zone(nodes, other).empty(),
                            "zone " + Geometry::zone_name(zone) +
                              ": every cell and node carries it");
    }

  // The notch removes the coarse cells centred at x = 2.5, y = 2.5 mm (x index
  // 2 of 6, y index 2 of 3), through the thickness: 2 coarse cells.
  Triangulation<3> tria;
  scene.create_triangulation(tria);
  std::map<unsigned int, unsigned int> faces;
  for (const auto &cell : tria.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->at_boundary())
        ++faces[cell->face(f)->boundary_id()];
  // Refined once: 4 fine faces per coarse face. Coarse faces per id, with
  // the two notch cells (at the upper y face) removed:
  // x: 3 x 2 each; y lower 6 x 2, y upper 6 x 2 - 2 (the notch's own
  // outer faces are gone); z: 6 x 3 - 1 each (one notch cell per face);
  // notch: faces towards the body: x lower/upper neighbours 2 + 2, y lower
  // neighbour 2.
  const std::map<unsigned int, unsigned int> expected = {{0, 4 * 6},
                                                         {1, 4 * 6},
                                                         {2, 4 * 12},
                                                         {3, 4 * 10},
                                                         {4, 4 * 17},
                                                         {5, 4 * 17},
                                                         {6, 4 * 6}};
  std::ostringstream                         got;
  for (const auto &f : faces)
    got << f.first << ":" << f.second << " ";
  perideal_tests::check(faces == expected,
                        "box faces carry 0 ... 5, notch faces 6",
                        got.str());
}
