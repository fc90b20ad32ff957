// The scene from a mesh file: a box written with deal.II's GridOut (UCD)
// and read back through "Mesh source = file" with a notch, next to the same
// box generated directly. Exact properties: both give the same PD nodes
// (count, positions as a set, volumes), and the node volumes sum to the
// box volume minus the removed cells.

#include <perideal/geometry/scene.h>
#include <perideal/pd/node_set.h>

#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_out.h>

#include "tests.h"

#include <algorithm>
#include <fstream>

using namespace dealii;
using namespace perideal;

namespace
{
  PD::NodeSet
  nodes_of(const std::string &geometry)
  {
    ParameterHandler prm;
    perideal_tests::parse_from_string(prm, geometry);
    Geometry::Scene scene;
    scene.parse_parameters(prm);
    Triangulation<3> tria;
    scene.create_triangulation(tria);
    return PD::create_nodes(tria);
  }
} // namespace

int
main()
{
  perideal_tests::initlog();
  {
    Triangulation<3> box;
    GridGenerator::subdivided_hyper_rectangle(box,
                                              {8, 4, 3},
                                              Point<3>(0, 0, 0),
                                              Point<3>(0.008, 0.004, 0.003));
    std::ofstream out("box.ucd");
    GridOut().write_ucd(box, out);
  }
  const std::string notch = "set Notches = 0.003, -1, -1, 0.005, 0.002, 1\n";
  const PD::NodeSet from_file = nodes_of(
    "subsection Geometry\nset Mesh source = file\nset Mesh file = box.ucd\n" +
    notch + "end\n");
  const PD::NodeSet from_box = nodes_of(
    "subsection Geometry\nset Box lower corner = 0,0,0\nset Box upper corner = 0.008, 0.004, 0.003\n"
    "set Subdivisions = 8, 4, 3\n" +
    notch + "end\n");

  auto sorted = [](const PD::NodeSet &n) {
    std::vector<std::array<double, 4>> v;
    for (unsigned int i = 0; i < n.n_owned; ++i)
      v.push_back({n.reference_position[i][0],
                   n.reference_position[i][1],
                   n.reference_position[i][2],
                   n.volume[i]});
    std::sort(v.begin(), v.end());
    return v;
  };
  const auto a = sorted(from_file), b = sorted(from_box);
  double     diff = 0, volume = 0;
  for (unsigned int i = 0; i < std::min(a.size(), b.size()); ++i)
    for (unsigned int k = 0; k < 4; ++k)
      diff =
        std::max(diff, std::abs(a[i][k] - b[i][k]) / (k < 3 ? 1e-3 : 1e-9));
  for (const auto &e : a)
    volume += e[3];
  // 8 x 4 x 3 cells of 1 mm^3; the notch removes 2 x 2 x 3 of them.
  perideal_tests::check(a.size() == 96 - 12,
                        "84 nodes from the file",
                        std::to_string(a.size()));
  perideal_tests::check(a.size() == b.size() && diff < 1e-12,
                        "file and box give the same nodes");
  perideal_tests::check(std::abs(volume - 84e-9) < 1e-12 * 84e-9,
                        "volumes sum to the body's volume");
}
