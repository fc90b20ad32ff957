#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/geometry/boundary_conditions.h>

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/vector.h>

#include <cmath>
#include <sstream>

namespace perideal
{
  namespace Geometry
  {
    void
    BoundaryConditionParameters::declare_parameters(
      dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      const BoundaryCondition defaults;
      std::string             components;
      for (unsigned int d = 0; d < 3; ++d)
        if (defaults.components[d])
          components +=
            (components.empty() ? "" : ", ") + std::string(1, "xyz"[d]);
      for (unsigned int c = 1; c <= max_conditions; ++c)
        {
          prm.enter_subsection("Boundary condition " + std::to_string(c));
          prm.declare_entry("Type",
                            BoundaryCondition::default_type,
                            Selection("none|displacement|velocity"),
                            "What is prescribed on the region: nothing, the "
                            "displacement [m] or the velocity [m/s].");
          prm.declare_entry("Region",
                            BoundaryCondition::default_region,
                            Anything(),
                            "'all', 'box x0,y0,z0,x1,y1,z1' or 'plane "
                            "px,py,pz,nx,ny,nz' (reference coordinates [m]). "
                            "Peridynamic nodes held on one layer (a plane) "
                            "act as a support offset by up to half a "
                            "horizon, by an amount that depends on the "
                            "horizon; a box a horizon thick makes it nearly "
                            "independent of it (doc/verification.md).");
          prm.declare_entry("Tolerance",
                            "0",
                            Double(0),
                            "Distance [m] by which a box is widened and "
                            "within which a node belongs to a plane; 0: half "
                            "the node spacing.");
          prm.declare_entry("Components",
                            components,
                            MultipleSelection("x|y|z"),
                            "Components that are prescribed. A component "
                            "of a node takes one condition: two conditions "
                            "that set the same one are refused.");
          prm.declare_entry("Function",
                            BoundaryCondition::default_function,
                            Anything(),
                            "Three expressions in x, y, z (reference "
                            "position) and t, separated by ';'. Checked at "
                            "set-up over [0, End time] at nodes of the "
                            "region: every prescribed component must be "
                            "finite, a velocity at most 10 times the "
                            "dilatational wave speed (where a run stops as a "
                            "runaway) and a displacement at "
                            "most 100 times the body's diagonal.");
          prm.declare_entry("Function constants",
                            "",
                            Anything(),
                            "Constants for Function: 'name=value, ...'.");
          prm.declare_entry("Boundary id",
                            std::to_string(defaults.boundary_id),
                            Integer(-1),
                            "Finite elements only: prescribe the nodes on "
                            "the faces with this boundary id instead of "
                            "those in Region; -1: use Region. For a box the "
                            "ids are 0/1 at x min/max, 2/3 at y, 4/5 at z, 6 "
                            "on notch faces.");
          prm.leave_subsection();
        }
    }



    void
    BoundaryConditionParameters::parse_parameters(dealii::ParameterHandler &prm,
                                                  const double spacing)
    {
      conditions.clear();
      for (unsigned int c = 1; c <= max_conditions; ++c)
        {
          const std::string section = "Boundary condition " + std::to_string(c);
          prm.enter_subsection(section);
          const std::string type = prm.get("Type");
          if (type != "none")
            {
              BoundaryCondition bc;
              bc.name                = section;
              bc.type                = type == "velocity" ?
                                         BoundaryCondition::Type::velocity :
                                         BoundaryCondition::Type::displacement;
              const double tol       = prm.get_double("Tolerance");
              bc.region              = Region::parse(prm.get("Region"),
                                        tol > 0 ? tol : 0.5 * spacing,
                                        section + "/Region");
              const std::string comp = prm.get("Components");
              for (unsigned int d = 0; d < 3; ++d)
                bc.components[d] =
                  comp.find(std::string(1, "xyz"[d])) != std::string::npos;
              if (!bc.components[0] && !bc.components[1] && !bc.components[2])
                throw InputError(section + "/Components",
                                 "names no component, so the condition would "
                                 "set nothing; list x, y and/or z");
              bc.function = Base::make_function(
                prm.get("Function"),
                Base::parse_constants(prm.get("Function constants"),
                                      section + "/Function constants"),
                3,
                section + "/Function");
              bc.boundary_id = prm.get_integer("Boundary id");
              conditions.push_back(std::move(bc));
            }
          prm.leave_subsection();
        }
    }



    void
    InitialConditionParameters::declare_parameters(
      dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.enter_subsection("Initial conditions");
      prm.declare_entry("Displacement",
                        default_initial_function,
                        Anything(),
                        "u at t = 0 [m]: three expressions in x, y, z "
                        "separated by ';'. The body is displaced from its "
                        "stress-free reference and carries the stress of "
                        "that strain from the start (the finite elements' "
                        "law; at a peridynamic node the rate form "
                        "integrated along the pure stretch). Checked at "
                        "set-up at nodes of the body: finite and at most "
                        "100 times the body's diagonal.");
      prm.declare_entry("Velocity",
                        default_initial_function,
                        Anything(),
                        "v at t = 0 [m/s], e.g. '394*x; -130*y; -130*z'. "
                        "Checked at set-up at nodes of the body: finite "
                        "and at most 10 times the dilatational wave speed "
                        "(a node would cross some 10 spacings per stable "
                        "step, and a run stops at this speed as a runaway; "
                        "such a speed is a slip of units).");
      prm.declare_entry("Function constants",
                        "",
                        Anything(),
                        "Constants for both expressions: 'name=value, ...'.");
      prm.leave_subsection();
      prm.enter_subsection("Body force");
      prm.declare_entry("Acceleration",
                        default_body_acceleration,
                        Anything(),
                        "Body force per unit mass [m/s^2] in x, y, z, t. "
                        "Checked at set-up over [0, End time]: finite, and "
                        "at most the acceleration that reaches 10 times "
                        "the dilatational wave speed within End time.");
      prm.declare_entry("Function constants", "", Anything(), "");
      prm.leave_subsection();
    }



    void
    InitialConditionParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Initial conditions");
      const auto constants =
        Base::parse_constants(prm.get("Function constants"),
                              "Initial conditions/Function constants");
      displacement = Base::make_function(prm.get("Displacement"),
                                         constants,
                                         3,
                                         "Initial conditions/Displacement",
                                         false);
      velocity     = Base::make_function(prm.get("Velocity"),
                                     constants,
                                     3,
                                     "Initial conditions/Velocity",
                                     false);
      prm.leave_subsection();
      prm.enter_subsection("Body force");
      has_body_force = false;
      for (const std::string &c :
           dealii::Utilities::split_string_list(prm.get("Acceleration"), ';'))
        has_body_force |= (c != "0");
      body_acceleration = Base::make_function(
        prm.get("Acceleration"),
        Base::parse_constants(prm.get("Function constants"),
                              "Body force/Function constants"),
        3,
        "Body force/Acceleration");
      prm.leave_subsection();
    }



    void
    check_function_values(dealii::FunctionParser<3>           &function,
                          const std::array<bool, 3>           &components,
                          const std::vector<dealii::Point<3>> &points,
                          const double                         end_time,
                          const double                         bound,
                          const std::string                   &unit,
                          const std::string                   &bound_reason,
                          const std::string                   &parameter)
    {
      // 17 times over the window: a function that leaves the range within
      // it (sqrt(1e-5 - t)) is caught, not only one bad at t = 0.
      const unsigned int  n_times = end_time > 0 ? 16 : 0;
      std::vector<double> times;
      for (unsigned int k = 0; k <= n_times; ++k)
        times.push_back(n_times == 0 ? 0. : end_time * k / n_times);
      dealii::FunctionParser<3> &f           = function;
      const double               time_before = f.get_time();
      dealii::Vector<double>     value(3);
      std::string                expression;
      for (const std::string &e : function.get_expressions())
        expression += (expression.empty() ? "" : "; ") + e;
      for (const double t : times)
        {
          f.set_time(t);
          for (const dealii::Point<3> &p : points)
            {
              f.vector_value(p, value);
              for (unsigned int d = 0; d < 3; ++d)
                if (components[d] &&
                    !(std::isfinite(value[d]) && std::abs(value[d]) <= bound))
                  {
                    f.set_time(time_before);
                    std::ostringstream msg;
                    msg << "'" << expression << "' ";
                    if (std::isnan(value[d]))
                      msg << "is nan";
                    else if (std::isinf(value[d]))
                      msg << "is " << (value[d] > 0 ? "inf" : "-inf");
                    else
                      msg << "gives " << value[d] << " " << unit;
                    msg << " in "
                        << "xyz"[d] << " at (" << p << ")";
                    if (n_times > 0)
                      msg << ", t = " << t << " s";
                    if (std::isfinite(value[d]))
                      msg << ", beyond " << bound << " " << unit << " ("
                          << bound_reason << ")";
                    throw InputError(parameter, msg.str());
                  }
            }
        }
      f.set_time(time_before);
    }



    std::vector<dealii::Point<3>>
    points_in(const std::vector<dealii::Point<3>> &points,
              const Region                        &region,
              const int                            boundary_id,
              const ValueBounds                   &bounds)
    {
      std::vector<dealii::Point<3>> selected;
      if (boundary_id < 0)
        {
          for (const dealii::Point<3> &p : points)
            if (region.contains(p))
              selected.push_back(p);
        }
      else if (bounds.is_box && boundary_id < 6)
        {
          // Face 2d (lower) or 2d + 1 (upper) normal to axis d.
          const unsigned int d     = boundary_id / 2;
          const double       plane = boundary_id % 2 == 0 ?
                                       bounds.box.lower_bound(d) :
                                       bounds.box.upper_bound(d);
          const double       tol   = 1e-9 * bounds.box.side_length(d);
          for (const dealii::Point<3> &p : points)
            if (std::abs(p[d] - plane) <= tol)
              selected.push_back(p);
        }
      return selected;
    }



    void
    BoundaryConditionParameters::check_values(
      const std::vector<dealii::Point<3>> &points,
      const ValueBounds                   &bounds) const
    {
      for (const BoundaryCondition &bc : conditions)
        {
          const bool velocity = bc.type == BoundaryCondition::Type::velocity;
          check_function_values(
            *bc.function,
            bc.components,
            points_in(points, bc.region, bc.boundary_id, bounds),
            bounds.end_time,
            velocity ? bounds.speed : bounds.displacement,
            velocity ? "m/s" : "m",
            velocity ? "10 times the dilatational wave speed" :
                       "100 times the body's diagonal",
            bc.name + "/Function");
        }
    }



    void
    InitialConditionParameters::check_orientation(
      const std::vector<dealii::Point<3>> &points,
      const dealii::BoundingBox<3>        &box) const
    {
      // F = I + grad u by central differences of the function (smooth
      // between the points; the regions check det F again at every node
      // or quadrature point when the run starts).
      const auto [lo, hi]      = box.get_boundary_points();
      const double           h = 1e-6 * lo.distance(hi);
      dealii::Vector<double> plus(3), minus(3);
      for (const dealii::Point<3> &p : points)
        {
          dealii::Tensor<2, 3> F = dealii::unit_symmetric_tensor<3>();
          for (unsigned int e = 0; e < 3; ++e)
            {
              dealii::Point<3> a = p, b = p;
              a[e] += h;
              b[e] -= h;
              displacement->vector_value(a, plus);
              displacement->vector_value(b, minus);
              for (unsigned int c = 0; c < 3; ++c)
                F[c][e] += (plus[c] - minus[c]) / (2 * h);
            }
          if (!(dealii::determinant(F) > 0))
            {
              std::ostringstream where;
              where << "the initial displacement inverts the material at (" << p
                    << "): det F = " << dealii::determinant(F)
                    << " (F = I + grad u must have a positive determinant)";
              throw InputError("Initial conditions/Displacement", where.str());
            }
        }
    }



    void
    InitialConditionParameters::check_values(
      const std::vector<dealii::Point<3>> &points,
      const ValueBounds                   &bounds) const
    {
      const std::array<bool, 3> all{{true, true, true}};
      check_function_values(*displacement,
                            all,
                            points,
                            -1,
                            bounds.displacement,
                            "m",
                            "100 times the body's diagonal",
                            "Initial conditions/Displacement");
      check_orientation(points, bounds.box);
      check_function_values(*velocity,
                            all,
                            points,
                            -1,
                            bounds.speed,
                            "m/s",
                            "10 times the dilatational wave speed",
                            "Initial conditions/Velocity");
      check_function_values(*body_acceleration,
                            all,
                            points,
                            bounds.end_time,
                            bounds.acceleration,
                            "m/s^2",
                            "it would reach 10 times the dilatational wave "
                            "speed within End time",
                            "Body force/Acceleration");
    }
  } // namespace Geometry
} // namespace perideal
