#ifndef perideal_tests_box_nodes_h
#define perideal_tests_box_nodes_h

// The peridynamic nodes of a box lattice (with notches, if any), for the
// tests that build a model by hand.

#include <perideal/geometry/scene.h>
#include <perideal/pd/node_set.h>

#include <deal.II/grid/tria.h>

#include <vector>

namespace perideal_tests
{
  inline perideal::PD::NodeSet
  box_nodes(const dealii::Point<3>                    &lower,
            const dealii::Point<3>                    &upper,
            const std::vector<unsigned int>           &subdivisions,
            const std::vector<dealii::BoundingBox<3>> &notches = {})
  {
    perideal::Geometry::Scene scene;
    scene.set_box(lower, upper, subdivisions, notches);
    dealii::Triangulation<3> tria;
    scene.create_triangulation(tria);
    return perideal::PD::create_nodes(tria);
  }
} // namespace perideal_tests

#endif
