#ifndef perideal_materials_material_parameters_h
#define perideal_materials_material_parameters_h

#include <perideal/materials/material_model.h>

#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <vector>

namespace perideal
{
  namespace Materials
  {
    /**
     * The subsection "Material": one isotropic material shared by the
     * peridynamic and the finite element side.
     */
    struct MaterialParameters
    {
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** "elastic" or "von Mises". */
      std::string model          = "elastic";
      double      density        = 7800;  ///< [kg/m^3]
      double      youngs_modulus = 200e9; ///< [Pa]
      double      poissons_ratio = 0.3;
      double      yield_strength = 1e300; ///< initial yield stress [Pa]
      double      hardening_modulus =
        0; ///< d(yield stress)/d(eq. plastic strain) [Pa]

      double
      lame_lambda() const;
      double
      shear_modulus() const;
      double
      bulk_modulus() const;
      /** Dilatational wave speed sqrt((lambda + 2 mu) / rho). */
      double
      dilatational_wave_speed() const;

      /** Poisson's ratio above which the volumetric response counts as
       * stiff (a warning). */
      static constexpr double warning_poissons_ratio = 0.45;

      /** Warnings about values at the edge of the model's range. */
      std::vector<std::string>
      warnings() const;

      /** The constitutive model these parameters describe. */
      std::unique_ptr<MaterialModel>
      create_model() const;
    };
  } // namespace Materials
} // namespace perideal

#endif
