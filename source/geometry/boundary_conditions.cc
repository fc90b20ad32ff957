#include <perideal/geometry/boundary_conditions.h>
#include <perideal/io/input_error.h>
#include <perideal/io/parameter_tools.h>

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
      for (unsigned int c = 1; c <= max_conditions; ++c)
        {
          prm.enter_subsection("Boundary condition " + std::to_string(c));
          prm.declare_entry("Type",
                            "none",
                            Selection("none|displacement|velocity"),
                            "What is prescribed on the region: nothing, the "
                            "displacement [m] or the velocity [m/s].");
          prm.declare_entry("Region",
                            "all",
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
                            "x, y, z",
                            MultipleSelection("x|y|z"),
                            "Components that are prescribed.");
          prm.declare_entry("Function",
                            "0; 0; 0",
                            Anything(),
                            "Three expressions in x, y, z (reference "
                            "position) and t, separated by ';'.");
          prm.declare_entry("Function constants",
                            "",
                            Anything(),
                            "Constants for Function: 'name=value, ...'.");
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
              bc.function = IO::make_function(
                prm.get("Function"),
                IO::parse_constants(prm.get("Function constants"),
                                    section + "/Function constants"),
                3,
                section + "/Function");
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
                        "0; 0; 0",
                        Anything(),
                        "u at t = 0 [m]: three expressions in x, y, z "
                        "separated by ';'.");
      prm.declare_entry("Velocity",
                        "0; 0; 0",
                        Anything(),
                        "v at t = 0 [m/s], e.g. '394*x; -130*y; -130*z'.");
      prm.declare_entry("Function constants",
                        "",
                        Anything(),
                        "Constants for both expressions: 'name=value, ...'.");
      prm.leave_subsection();
      prm.enter_subsection("Body force");
      prm.declare_entry("Acceleration",
                        "0; 0; 0",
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
        IO::parse_constants(prm.get("Function constants"),
                            "Initial conditions/Function constants");
      displacement = IO::make_function(prm.get("Displacement"),
                                       constants,
                                       3,
                                       "Initial conditions/Displacement",
                                       false);
      velocity     = IO::make_function(prm.get("Velocity"),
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
      body_acceleration =
        IO::make_function(prm.get("Acceleration"),
                          IO::parse_constants(prm.get("Function constants"),
                                              "Body force/Function constants"),
                          3,
                          "Body force/Acceleration");
      prm.leave_subsection();
    }
  } // namespace Geometry
} // namespace perideal
