#include <perideal/materials/linear_elastic.h>

namespace perideal
{
  namespace Materials
  {
    LinearElastic::LinearElastic(const double lambda, const double mu)
      : lambda(lambda)
      , mu(mu)
    {}



    void
    LinearElastic::update_stress(const dealii::SymmetricTensor<2, 3> &d,
                                 const double                         dt,
                                 MaterialState &state) const
    {
      state.stress +=
        dt * (lambda * dealii::trace(d) * dealii::unit_symmetric_tensor<3>() +
              2. * mu * d);
    }
  } // namespace Materials
} // namespace perideal
