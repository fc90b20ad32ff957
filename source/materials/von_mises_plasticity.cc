#include <perideal/materials/stress_measures.h>
#include <perideal/materials/von_mises_plasticity.h>

#include <cmath>

namespace perideal
{
  namespace Materials
  {
    VonMisesPlasticity::VonMisesPlasticity(const double lambda,
                                           const double mu,
                                           const double yield_strength,
                                           const double hardening_modulus)
      : lambda(lambda)
      , mu(mu)
      , yield_strength(yield_strength)
      , hardening_modulus(hardening_modulus)
    {}



    void
    VonMisesPlasticity::update_stress(const dealii::SymmetricTensor<2, 3> &d,
                                      const double                         dt,
                                      MaterialState &state) const
    {
      // Elastic predictor.
      const dealii::SymmetricTensor<2, 3> trial =
        state.stress +
        dt * (lambda * dealii::trace(d) * dealii::unit_symmetric_tensor<3>() +
              2. * mu * d);
      const dealii::SymmetricTensor<2, 3> s = dealii::deviator(trial);
      const double                        q = von_mises_of_deviator(s);
      const double                        current_yield =
        yield_strength + hardening_modulus * state.equivalent_plastic_strain;
      const double f = q - current_yield;
      if (f <= 0)
        {
          state.stress = trial;
          return;
        }
      // Radial return: with associated flow the deviator shrinks along
      // itself; the consistency condition is linear for linear hardening.
      const double delta_gamma = f / (3. * mu + hardening_modulus);
      state.stress             = trial - (3. * mu * delta_gamma / q) * s;
      state.equivalent_plastic_strain += delta_gamma;
    }
  } // namespace Materials
} // namespace perideal
