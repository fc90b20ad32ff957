#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/geometry/boundary_conditions.h>

#include <deal.II/base/utilities.h>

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
                            "px,py,pz,nx,ny,nz' (reference coordinates [m]).");
          prm.declare_entry("Tolerance",
                            "0",
                            Double(0),
                            "Distance [m] by which a box is widened and "
                            "within which a node belongs to a plane; 0: half "
                            "the node spacing.");
          prm.declare_entry("Components",
                            components,
                            MultipleSelection("x|y|z"),
                            "Components that are prescribed.");
          prm.declare_entry("Function",
                            BoundaryCondition::default_function,
                            Anything(),
                            "Three expressions in x, y, z (reference "
                            "position) and t, separated by ';'.");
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
                        "separated by ';'.");
      prm.declare_entry("Velocity",
                        default_initial_function,
                        Anything(),
                        "v at t = 0 [m/s], e.g. '394*x; -130*y; -130*z'.");
      prm.declare_entry("Function constants",
                        "",
                        Anything(),
                        "Constants for both expressions: 'name=value, ...'.");
      prm.leave_subsection();
      prm.enter_subsection("Body force");
      prm.declare_entry("Acceleration",
                        default_body_acceleration,
                        Anything(),
                        "Body force per unit mass [m/s^2] in x, y, z, t.");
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
  } // namespace Geometry
} // namespace perideal
