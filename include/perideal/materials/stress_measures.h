#ifndef perideal_materials_stress_measures_h
#define perideal_materials_stress_measures_h

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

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

    /** cof A = det(A) A^-T: row a is the cross product of rows a + 1 and
     * a + 2 of @p A (no division, unlike deal.II's det(A) invert(A)).
     * With it P = J sigma F^-T = sigma cof F. */
    inline dealii::Tensor<2, 3>
    cofactor(const dealii::Tensor<2, 3> &A)
    {
      dealii::Tensor<2, 3> C;
      for (unsigned int a = 0; a < 3; ++a)
        {
          const unsigned int b = (a + 1) % 3, c = (a + 2) % 3;
          C[a][0] = A[b][1] * A[c][2] - A[b][2] * A[c][1];
          C[a][1] = A[b][2] * A[c][0] - A[b][0] * A[c][2];
          C[a][2] = A[b][0] * A[c][1] - A[b][1] * A[c][0];
        }
      return C;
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
