#ifndef perideal_coupling_coupling_parameters_h
#define perideal_coupling_coupling_parameters_h

#include <perideal/coupling/blending.h>
#include <perideal/geometry/scene.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/parameter_handler.h>

#include <vector>

namespace perideal
{
  namespace Coupling
  {
    /**
     * The subsection "Coupling" of Simulation/Model = coupled: where the
     * body is peridynamic, how wide the overlap is, its blending profile,
     * and the finite element mesh of the rest (a coarse grid of the box,
     * refined towards the zone).
     */
    struct CouplingParameters
    {
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read the subsection and check it against @p scene and the horizon
       * @p horizon of its lattice: the zone inside the body, notches inside
       * the zone, an overlap of at least one horizon, room for the overlap
       * and the ghost layer in the body beyond every inner face of the zone,
       * and zone faces on the coarse grid. Errors name the parameter.
       */
      void
      parse_parameters(dealii::ParameterHandler &prm,
                       const Geometry::Scene    &scene,
                       const double              horizon);

      /** Boxes where only peridynamics acts (alpha = 1). */
      std::vector<dealii::BoundingBox<3>> pd_zone;
      /** Width of the overlap in horizons. */
      double  overlap_horizons = 4;
      Profile profile          = Profile::quintic;
      /** Coarse finite element cells per direction of the box. */
      std::vector<unsigned int> fe_subdivisions = {1, 1, 1};
      /** Refinement steps of the finite element mesh towards the zone. */
      unsigned int fe_refinements = 0;
    };
  } // namespace Coupling
} // namespace perideal

#endif
