#ifndef perideal_materials_material_model_h
#define perideal_materials_material_model_h

#include <deal.II/base/symmetric_tensor.h>

#include <string>

namespace perideal
{
  namespace Materials
  {
    /**
     * History of one material point, in the unrotated frame of the
     * Flanagan-Taylor update.
     */
    struct MaterialState
    {
      /** Unrotated Cauchy stress R^T sigma R [Pa]. */
      dealii::SymmetricTensor<2, 3> stress;
      /** Equivalent plastic strain (0 for elastic models). */
      double equivalent_plastic_strain = 0;
    };

    /**
     * A rate-form constitutive model in the unrotated configuration: it
     * advances the unrotated Cauchy stress over a step from the unrotated
     * rate of deformation d = R^T D R (Warren et al. 2009, section 3.1).
     * A new model is one class derived from this one.
     */
    class MaterialModel
    {
    public:
      virtual ~MaterialModel() = default;

      /** Advance @p state over @p dt with the constant rate @p d. */
      virtual void
      update_stress(const dealii::SymmetricTensor<2, 3> &d,
                    const double                         dt,
                    MaterialState                       &state) const = 0;

      /** Name as written in the parameter file. */
      virtual std::string
      name() const = 0;
    };
  } // namespace Materials
} // namespace perideal

#endif
