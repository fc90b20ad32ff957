#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/materials/linear_elastic.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/materials/von_mises_plasticity.h>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace perideal
{
  namespace Materials
  {
    void
    MaterialParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      const MaterialParameters defaults;
      prm.enter_subsection("Material");
      prm.declare_entry("Model",
                        defaults.model,
                        Selection("elastic|von Mises"),
                        "elastic: isotropic hypoelastic; von Mises: "
                        "elastic-plastic with linear isotropic hardening.");
      prm.declare_entry("Density",
                        Base::to_string(defaults.density),
                        Double(),
                        "Mass density [kg/m^3], > 0.");
      prm.declare_entry("Young's modulus",
                        Base::to_string(defaults.youngs_modulus),
                        Double(),
                        "[Pa], > 0.");
      prm.declare_entry("Poisson's ratio",
                        Base::to_string(defaults.poissons_ratio),
                        Double(),
                        "In (-1, 0.5).");
      prm.declare_entry("Yield strength",
                        Base::to_string(defaults.yield_strength),
                        Double(),
                        "Initial yield stress in uniaxial tension [Pa], > 0 "
                        "(von Mises model only).");
      prm.declare_entry("Hardening modulus",
                        Base::to_string(defaults.hardening_modulus),
                        Double(),
                        "Plastic modulus H [Pa], >= 0: the yield stress grows "
                        "as Yield strength + H * (equivalent plastic strain); "
                        "the uniaxial elastic-plastic tangent is E H/(E + H). "
                        "0 is perfect plasticity.");
      prm.leave_subsection();
    }



    void
    MaterialParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Material");
      model             = prm.get("Model");
      density           = prm.get_double("Density");
      youngs_modulus    = prm.get_double("Young's modulus");
      poissons_ratio    = prm.get_double("Poisson's ratio");
      yield_strength    = prm.get_double("Yield strength");
      hardening_modulus = prm.get_double("Hardening modulus");
      prm.leave_subsection();
      require(density > 0, "Material/Density", "must be positive");
      require(youngs_modulus > 0,
              "Material/Young's modulus",
              "must be positive");
      require(poissons_ratio > -1 && poissons_ratio < 0.5,
              "Material/Poisson's ratio",
              "must lie in the open interval (-1, 0.5)");
      require(yield_strength > 0,
              "Material/Yield strength",
              "must be positive");
      require(hardening_modulus >= 0,
              "Material/Hardening modulus",
              "must not be negative");
      // No elastic wave outruns light: a faster one is a slip of units,
      // and near the overflow of doubles the stable step cannot be found.
      const double c_light = 299792458;
      const double c_d     = dilatational_wave_speed();
      if (!(c_d < c_light))
        {
          // With a shear wave below it, the Poisson's ratio is to blame.
          const bool blame_ratio =
            std::sqrt(shear_modulus() / density) < c_light;
          std::ostringstream msg;
          if (blame_ratio)
            msg << std::setprecision(15) << poissons_ratio
                << std::setprecision(6)
                << ", so close to 0.5 (with Young's modulus " << youngs_modulus
                << " Pa and Density " << density << " kg/m^3),";
          else
            msg << youngs_modulus << " Pa with Material/Density = " << density
                << " kg/m^3 (Poisson's ratio " << poissons_ratio << ")";
          msg << " gives a dilatational wave speed of " << c_d
              << " m/s, which is not below the speed of light (" << c_light
              << " m/s)"
              << (blame_ratio ? "" : ": check the units (Pa, kg/m^3)");
          throw InputError(blame_ratio ? "Material/Poisson's ratio" :
                                         "Material/Young's modulus",
                           msg.str());
        }
    }



    double
    MaterialParameters::lame_lambda() const
    {
      return youngs_modulus * poissons_ratio /
             ((1 + poissons_ratio) * (1 - 2 * poissons_ratio));
    }



    double
    MaterialParameters::shear_modulus() const
    {
      return youngs_modulus / (2 * (1 + poissons_ratio));
    }



    double
    MaterialParameters::bulk_modulus() const
    {
      return youngs_modulus / (3 * (1 - 2 * poissons_ratio));
    }



    double
    MaterialParameters::dilatational_wave_speed() const
    {
      return std::sqrt((lame_lambda() + 2 * shear_modulus()) / density);
    }



    std::unique_ptr<MaterialModel>
    MaterialParameters::create_model() const
    {
      if (model == "von Mises")
        return std::make_unique<VonMisesPlasticity>(lame_lambda(),
                                                    shear_modulus(),
                                                    yield_strength,
                                                    hardening_modulus);
      return std::make_unique<LinearElastic>(lame_lambda(), shear_modulus());
    }


    std::vector<std::string>
    MaterialParameters::warnings() const
    {
      std::vector<std::string> out;
      if (poissons_ratio > warning_poissons_ratio)
        {
          std::ostringstream msg;
          msg << "Material/Poisson's ratio = " << poissons_ratio << " is above "
              << warning_poissons_ratio
              << ": the volumetric response is stiff (bulk modulus "
              << bulk_modulus() << " Pa, " << bulk_modulus() / youngs_modulus
              << " times E), the dilatational wave speed is "
              << dilatational_wave_speed()
              << " m/s and the stable time step shrinks with it";
          out.push_back(msg.str());
        }
      return out;
    }
  } // namespace Materials
} // namespace perideal
