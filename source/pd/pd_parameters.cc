#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/pd/influence_function.h>
#include <perideal/pd/pd_parameters.h>

namespace perideal
{
  namespace PD
  {
    void
    PDParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      const PDParameters defaults;
      prm.enter_subsection("Peridynamics");
      prm.declare_entry("Horizon",
                        Base::to_string(defaults.horizon),
                        Double(),
                        "Horizon delta [m]. 0: Horizon factor times the "
                        "lattice spacing.");
      prm.declare_entry("Horizon factor",
                        Base::to_string(defaults.horizon_factor),
                        Double(),
                        "m in delta = m dx when Horizon = 0, in (0, 50].");
      prm.declare_entry("Influence function",
                        defaults.influence_function,
                        Selection(InfluenceFunction::names()),
                        "w(|xi|): constant 1 (the paper's), conical "
                        "1 - r/delta, inverse distance delta/r, gaussian "
                        "exp(-(2r/delta)^2).");
      prm.declare_entry("Stabilization coefficient",
                        Base::to_string(defaults.stabilization_coefficient),
                        Double(),
                        "C_s >= 0 of the zero-energy-mode control T += mu w "
                        "C_s (c/delta) (Y - F xi) with the bond stiffness "
                        "c = 18 K/(pi delta^4). It vanishes for affine "
                        "motion. 0 switches it off.");
      prm.declare_entry("Maximum shape tensor condition number",
                        Base::to_string(defaults.max_shape_tensor_condition),
                        Double(),
                        "A node whose shape tensor K has a larger condition "
                        "number (or is singular) is detached once bonds "
                        "break, and rejected at start-up, > 1.");
      prm.leave_subsection();
    }



    void
    PDParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Peridynamics");
      horizon                   = prm.get_double("Horizon");
      horizon_factor            = prm.get_double("Horizon factor");
      influence_function        = prm.get("Influence function");
      stabilization_coefficient = prm.get_double("Stabilization coefficient");
      max_shape_tensor_condition =
        prm.get_double("Maximum shape tensor condition number");
      prm.leave_subsection();
      require(horizon >= 0,
              "Peridynamics/Horizon",
              "must be positive, or 0 to use Horizon factor");
      // 50 spacings: a family of some 520,000 bonds per node, far beyond
      // any study (2 ... 5); larger is a slip that would take hours to
      // set up.
      require(horizon_factor > 0 && horizon_factor <= 50,
              "Peridynamics/Horizon factor",
              "must be positive and at most 50");
      require(stabilization_coefficient >= 0,
              "Peridynamics/Stabilization coefficient",
              "must not be negative");
      require(max_shape_tensor_condition > 1,
              "Peridynamics/Maximum shape tensor condition number",
              "must exceed 1");
    }
  } // namespace PD
} // namespace perideal
