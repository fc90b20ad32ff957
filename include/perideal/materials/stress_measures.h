#ifndef perideal_materials_stress_measures_h
#define perideal_materials_stress_measures_h

#include <deal.II/base/symmetric_tensor.h>

#include <cmath>

namespace perideal
{
  namespace Materials
  {
    /**
     * The six independent entries of a symmetric 3 x 3 tensor, (i, j) in
     * the order xx, yy, zz, xy, xz, yz: the order of the stress and strain
     * columns in the probes and fields.
     */
    constexpr unsigned int symmetric_entries[6][2] =
      {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};

    /** The von Mises equivalent stress sqrt(3/2 s : s) of a deviatoric
     * stress @p s. */
    inline double
    von_mises_of_deviator(const dealii::SymmetricTensor<2, 3> &s)
    {
      return std::sqrt(1.5 * (s * s));
    }

    /** The von Mises equivalent stress of a stress @p sigma. */
    inline double
    von_mises_stress(const dealii::SymmetricTensor<2, 3> &sigma)
    {
      return von_mises_of_deviator(dealii::deviator(sigma));
    }
  } // namespace Materials
} // namespace perideal

#endif
