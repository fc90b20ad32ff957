#ifndef perideal_geometry_boundary_conditions_h
#define perideal_geometry_boundary_conditions_h

#include <perideal/geometry/region.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace perideal
{
  namespace Geometry
  {
    /** One prescribed motion on a region. */
    struct BoundaryCondition
    {
      enum class Type
      {
        displacement,
        velocity
      };
      /**
       * The declared defaults of the texts parsed into type, region and
       * function. Type none: the subsection prescribes nothing (so no
       * condition, and no Type value, exists for it); a default Region has
       * no text.
       */
      static constexpr const char *default_type     = "none";
      static constexpr const char *default_region   = "all";
      static constexpr const char *default_function = "0; 0; 0";

      Type                                       type = Type::displacement;
      Region                                     region;
      std::array<bool, 3>                        components{{true, true, true}};
      std::shared_ptr<dealii::FunctionParser<3>> function;
      /** Faces with this boundary id (finite elements), or -1 to select
       * by region. */
      int boundary_id = -1;
      /** The subsection it came from, for messages. */
      std::string name;
    };

    /**
     * The subsections "Boundary condition 1" ... "Boundary condition N":
     * prescribed displacement or velocity (functions of x, y, z, t of the
     * reference position) on a region, for chosen components. A
     * displacement condition on Region = all prescribes the motion of the
     * whole body (kinematic tests).
     */
    struct BoundaryConditionParameters
    {
      static constexpr unsigned int max_conditions = 6;

      static void
      declare_parameters(dealii::ParameterHandler &prm);
      /** @p spacing sets the default region tolerance (half of it). */
      void
      parse_parameters(dealii::ParameterHandler &prm, const double spacing);

      std::vector<BoundaryCondition> conditions;
    };

    /** The subsection "Initial conditions" and "Body force". */
    struct InitialConditionParameters
    {
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** u(x, y, z) at t = 0 [m]. */
      std::shared_ptr<dealii::FunctionParser<3>> displacement;
      /** v(x, y, z) at t = 0 [m/s]. */
      std::shared_ptr<dealii::FunctionParser<3>> velocity;
      /** The declared Displacement and Velocity: undeformed, at rest. */
      static constexpr const char *default_initial_function = "0; 0; 0";
      /** Body force per unit mass (an acceleration) b(x, y, z, t) [m/s^2]. */
      std::shared_ptr<dealii::FunctionParser<3>> body_acceleration;
      /** The declared Acceleration: no body force. */
      static constexpr const char *default_body_acceleration = "0; 0; 0";
      /** False if every component of the body force is the literal 0. */
      bool has_body_force = false;
    };
  } // namespace Geometry
} // namespace perideal

#endif
