#ifndef perideal_fem_subdomain_h
#define perideal_fem_subdomain_h

#include <perideal/fem/internal_force.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/point.h>

#include <functional>
#include <vector>

namespace perideal
{
  namespace FEM
  {
    /**
     * The part of the body that a coupled finite element region meshes:
     * the scene's box on a coarse grid of its own, minus the boxes another
     * region takes (their faces must lie on that grid), refined towards
     * them, with the weight of its energy and the probe points it serves.
     */
    struct Subdomain
    {
      /** Coarse cells of the box per direction. */
      std::vector<unsigned int> subdivisions;
      /** Boxes removed from the mesh (the peridynamic zone). */
      std::vector<dealii::BoundingBox<3>> removed;
      /** Distance of a point to the removed boxes [m]. */
      std::function<double(const dealii::Point<3> &)> distance_to_removed;
      /** Refinement steps: each refines the cells closer than
       * refinement_distance (plus half their diameter) to the removed
       * boxes. */
      unsigned int n_refinements       = 0;
      double       refinement_distance = 0;
      /** Weight of the finite element energy and mass (1 - alpha). */
      WeightFunction weight;
      /** The probe points this region samples. */
      std::vector<dealii::Point<3>> probes;
    };
  } // namespace FEM
} // namespace perideal

#endif
