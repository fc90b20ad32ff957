// A process's nodes made from the box lattice alone (create_lattice_nodes(),
// no mesh, no node list of the whole body) are exactly those it keeps of the
// whole body's node list built from the scene's mesh
// (distribute_nodes(create_nodes(tria))): the same Morton positions, global
// identities, owners, owned block and ghosts, and the same centres and
// volumes to the bit, for 1, 2 and 3 processes, on the notched bar's lattice
// and on a lattice of unequal cell edges with two notches. On the cubic
// lattice, the families found through the Morton bins (no sort) are those
// of the cell list sorted by position, entry for entry, at horizon factors
// 2.015, 3.015, 4.015 and 6.03 (a window of more than 128 bins) and with
// the notch cutting bonds; likewise for the nodes create_nodes() makes of a
// part of the mesh's cells (a coupling's PD part), which it marks a lattice
// too (and not when asked for the reversed order).

#include <perideal/geometry/scene.h>
#include <perideal/pd/bond_families.h>
#include <perideal/pd/lattice_nodes.h>
#include <perideal/pd/node_set.h>

#include <deal.II/grid/tria.h>

#include "tests.h"

#include <functional>

using namespace dealii;
using namespace perideal;

namespace
{
  /** Empty if equal, else the first field that differs. */
  std::string
  difference(const PD::NodeSet &a, const PD::NodeSet &b)
  {
    if (a.n_owned != b.n_owned || a.n_ghost != b.n_ghost ||
        a.n_global != b.n_global)
      return "node counts";
    if (a.spacing != b.spacing)
      return "spacing";
    if (a.owned_position != b.owned_position ||
        a.ghost_position != b.ghost_position)
      return "positions";
    if (a.owner != b.owner)
      return "owners";
    if (a.global_id != b.global_id)
      return "global ids";
    if (a.zone != b.zone)
      return "zones";
    if (a.volume != b.volume)
      return "volumes";
    if (a.lattice != b.lattice ||
        a.lattice_origin.distance(b.lattice_origin) > 1e-9 * a.spacing)
      return "lattice marks";
    for (unsigned int l = 0; l < a.n_local(); ++l)
      if (a.reference_position[l] != b.reference_position[l])
        return "centres";
    return "";
  }
} // namespace

int
main()
{
  perideal_tests::initlog();
  struct Case
  {
    std::string                 name;
    Point<3>                    lower, upper;
    std::vector<unsigned int>   n;
    std::vector<BoundingBox<3>> notches;
  };
  const std::vector<Case> cases = {
    {"notched bar lattice",
     Point<3>(-128.3e-3, -16.679e-3, -16.679e-3),
     Point<3>(128.3e-3, 16.679e-3, 16.679e-3),
     {100, 13, 13},
     {BoundingBox<3>(std::make_pair(Point<3>(-2.566e-3, -6.415e-3, -1),
                                    Point<3>(2.566e-3, 6.415e-3, 1)))}},
    {"unequal cells, two notches",
     Point<3>(-0.01, 0, 0.002),
     Point<3>(0.027, 0.011, 0.009),
     {29, 9, 6},
     {BoundingBox<3>(
        std::make_pair(Point<3>(0, -1, -1), Point<3>(0.003, 0.005, 1))),
      BoundingBox<3>(
        std::make_pair(Point<3>(0.015, 0.006, 0.004), Point<3>(0.02, 1, 1)))}}};
  const double horizon_factor = 3.015;
  for (const Case &c : cases)
    {
      Geometry::Scene scene;
      scene.set_box(c.lower, c.upper, c.n, c.notches);
      Triangulation<3> tria;
      scene.create_triangulation(tria);
      const PD::NodeSet all = PD::create_nodes(tria);
      for (const unsigned int n_ranks : {1u, 2u, 3u})
        {
          std::string differs;
          for (unsigned int rank = 0; rank < n_ranks && differs.empty(); ++rank)
            {
              const PD::NodeSet from_mesh = PD::distribute_nodes(
                all, rank, n_ranks, horizon_factor * all.spacing);
              const PD::NodeSet from_lattice = PD::create_lattice_nodes(
                scene, rank, n_ranks, [&](const double spacing) {
                  return horizon_factor * spacing;
                });
              differs = difference(from_mesh, from_lattice);
              if (!differs.empty())
                differs += " (rank " + std::to_string(rank) + ")";
            }
          perideal_tests::check(differs.empty(),
                                c.name + ", " + std::to_string(n_ranks) +
                                  " processes: the same nodes" +
                                  (differs.empty() ? "" :
                                                     "; differ: " + differs));
        }
      const bool cubic =
        PD::create_lattice_nodes(scene, 0, 1, [](const double h) {
          return h;
        }).lattice;
      perideal_tests::check(cubic == (c.name == "notched bar lattice"),
                            c.name + ": marked a cubic lattice only if it is");
      if (!cubic)
        continue;
      // At each horizon factor, on 1 and 3 processes: the families of the
      // nodes through the Morton bins, entry for entry those of the sorted
      // cell list.
      const auto check_families =
        [&](
          const std::string                                        &what,
          const std::vector<double>                                &factors,
          const std::function<PD::NodeSet(
            const double, const unsigned int, const unsigned int)> &nodes_for) {
          for (const double factor : factors)
            for (const unsigned int n_ranks : {1u, 3u})
              {
                bool same = true;
                for (unsigned int rank = 0; rank < n_ranks; ++rank)
                  {
                    const PD::NodeSet by_morton =
                      nodes_for(factor, rank, n_ranks);
                    PD::NodeSet by_sort            = by_morton;
                    by_sort.lattice                = false;
                    const double           horizon = factor * by_morton.spacing;
                    const PD::BondFamilies a       = PD::find_bond_families(
                      by_morton, horizon, PD::InfluenceFunction(), c.notches);
                    const PD::BondFamilies b = PD::find_bond_families(
                      by_sort, horizon, PD::InfluenceFunction(), c.notches);
                    same = same && by_morton.lattice && a.n_bonds() > 0 &&
                           a.offset == b.offset && a.neighbor == b.neighbor &&
                           a.family_volume == b.family_volume;
                  }
                perideal_tests::check(same,
                                      what + ", horizon factor " +
                                        std::to_string(factor).substr(0, 5) +
                                        ", " + std::to_string(n_ranks) +
                                        " processes: the same families "
                                        "through the Morton bins");
              }
        };
      perideal_tests::check(!PD::create_nodes(tria, true).lattice,
                            c.name + ": nodes in reversed order not marked");
      // A part of the body's cells (as a coupling keeps its PD part):
      // still a lattice, its families through the Morton bins those of
      // the sorted cell list.
      std::vector<std::uint8_t> keep(tria.n_active_cells(), 0);
      for (const auto &cell : tria.active_cell_iterators())
        keep[cell->active_cell_index()] = std::abs(cell->center()[0]) < 0.03;
      const PD::NodeSet part = PD::create_nodes(tria, false, keep);
      perideal_tests::check(part.lattice && part.n_global < all.n_global,
                            c.name + ": a part of its cells marked a lattice");
      check_families(c.name + ", a part",
                     {3.015, 6.03},
                     [&](const double       factor,
                         const unsigned int rank,
                         const unsigned int n_ranks) {
                       return PD::distribute_nodes(part,
                                                   rank,
                                                   n_ranks,
                                                   factor * part.spacing);
                     });
      check_families(c.name,
                     {2.015, 3.015, 4.015, 6.03},
                     [&](const double       factor,
                         const unsigned int rank,
                         const unsigned int n_ranks) {
                       return PD::create_lattice_nodes(
                         scene, rank, n_ranks, [&](const double spacing) {
                           return factor * spacing;
                         });
                     });
    }
}
