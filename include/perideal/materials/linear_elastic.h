#ifndef perideal_materials_linear_elastic_h
#define perideal_materials_linear_elastic_h

#include <perideal/materials/material_model.h>

namespace perideal
{
  namespace Materials
  {
    /**
     * Isotropic hypoelastic law in the unrotated frame:
     * s += dt (lambda tr(d) I + 2 mu d).
     */
    class LinearElastic : public MaterialModel
    {
    public:
      LinearElastic(const double lambda, const double mu);

      void
      update_stress(const dealii::SymmetricTensor<2, 3> &d,
                    const double                         dt,
                    MaterialState                       &state) const override;

      std::string
      name() const override
      {
        return "elastic";
      }

    private:
      const double lambda;
      const double mu;
    };
  } // namespace Materials
} // namespace perideal

#endif
