#ifndef perideal_materials_von_mises_plasticity_h
#define perideal_materials_von_mises_plasticity_h

#include <perideal/materials/material_model.h>

namespace perideal
{
  namespace Materials
  {
    /**
     * Von Mises elastic-plastic law with linear isotropic hardening and
     * associated flow, integrated by an elastic predictor and a radial
     * return (Taylor & Flanagan 1989). The yield stress is
     * sigma_y + H * (equivalent plastic strain); H is the plastic
     * (hardening) modulus, so in uniaxial tension the elastic-plastic
     * tangent is E H / (E + H).
     */
    class VonMisesPlasticity : public MaterialModel
    {
    public:
      VonMisesPlasticity(const double lambda,
                         const double mu,
                         const double yield_strength,
                         const double hardening_modulus);

      void
      update_stress(const dealii::SymmetricTensor<2, 3> &d,
                    const double                         dt,
                    MaterialState                       &state) const override;

      std::string
      name() const override
      {
        return "von Mises";
      }

    private:
      const double lambda;
      const double mu;
      const double yield_strength;
      const double hardening_modulus;
    };
  } // namespace Materials
} // namespace perideal

#endif
