#ifndef perideal_geometry_boundary_conditions_h
#define perideal_geometry_boundary_conditions_h

#include <perideal/geometry/region.h>

#include <deal.II/base/bounding_box.h>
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
     * Magnitudes that no sensible initial or boundary value reaches. A
     * larger value is a slip (units, a lost minus sign in an exponent) that
     * would otherwise surface steps later as an instability blamed on the
     * time step; the set-up checks reject it, naming the parameter.
     */
    struct ValueBounds
    {
      /** Speed [m/s]: 100 times the dilatational wave speed. At that speed
       * a node crosses some 100 spacings per stable time step. */
      double speed = 0;
      /** Displacement [m]: 100 times the body's diagonal. */
      double displacement = 0;
      /** Body force per unit mass [m/s^2]: the one that reaches the speed
       * bound within the end time. */
      double acceleration = 0;
      /** Traction [Pa]: 100 times Young's modulus. */
      double traction = 0;
      /** The end of the simulated time [s]: time-dependent functions are
       * checked over [0, end_time]. */
      double end_time = 0;
      /** The body's bounding box, for the faces of Boundary id 0 ... 5. */
      dealii::BoundingBox<3> box;
      /** Whether the body is a box (its faces carry the ids 0 ... 5). */
      bool is_box = true;
    };

    /**
     * Throw an InputError naming @p parameter if one of the @p components
     * of @p function at one of @p points (at the times 0 ... @p end_time,
     * for a time-dependent function; @p end_time < 0: at t = 0 only) is not
     * a finite number or exceeds @p bound in magnitude. The message quotes
     * the expression, the point and the value; @p unit and @p bound_reason
     * explain the bound.
     */
    void
    check_function_values(dealii::FunctionParser<3>           &function,
                          const std::array<bool, 3>           &components,
                          const std::vector<dealii::Point<3>> &points,
                          const double                         end_time,
                          const double                         bound,
                          const std::string                   &unit,
                          const std::string                   &bound_reason,
                          const std::string                   &parameter);

    /**
     * The @p points that a condition on @p region, or on the faces with
     * @p boundary_id if that is >= 0, acts on. Faces are known for the
     * ids 0 ... 5 of a box (@p bounds); other ids give no points.
     */
    std::vector<dealii::Point<3>>
    points_in(const std::vector<dealii::Point<3>> &points,
              const Region                        &region,
              const int                            boundary_id,
              const ValueBounds                   &bounds);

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

      /**
       * Check every condition's prescribed components at those of
       * @p points it acts on, over [0, end time]: finite, and within the
       * speed (velocity) or displacement bound.
       */
      void
      check_values(const std::vector<dealii::Point<3>> &points,
                   const ValueBounds                   &bounds) const;

      std::vector<BoundaryCondition> conditions;
    };

    /** The subsection "Initial conditions" and "Body force". */
    struct InitialConditionParameters
    {
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /**
       * Check the initial displacement and velocity and the body force at
       * @p points (nodes and vertices of the body): finite, and within
       * @p bounds.
       */
      void
      check_values(const std::vector<dealii::Point<3>> &points,
                   const ValueBounds                   &bounds) const;

      /**
       * Throw an InputError naming Initial conditions/Displacement if the
       * displacement inverts the material at one of @p points: det F <= 0
       * for F = I + grad u, grad u by central differences over a millionth
       * of @p box's diagonal (the displacement must be finite there).
       */
      void
      check_orientation(const std::vector<dealii::Point<3>> &points,
                        const dealii::BoundingBox<3>        &box) const;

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
