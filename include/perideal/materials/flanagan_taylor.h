#ifndef perideal_materials_flanagan_taylor_h
#define perideal_materials_flanagan_taylor_h

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

namespace perideal
{
  namespace Materials
  {
    /**
     * Left polar decomposition F = V R with R proper orthogonal and V
     * symmetric positive definite (the initial state of the objective
     * update, Warren et al. 2009 eq. 15). Requires det F > 0.
     */
    void
    polar_decomposition(const dealii::Tensor<2, 3> &F,
                        dealii::Tensor<2, 3>       &R,
                        dealii::Tensor<2, 3>       &V);

    /**
     * Rotation rate Omega = R' R^T of F = V R for the velocity gradient
     * L = D + W (eq. 21-22): omega = w + [tr(V) I - V]^-1 z with
     * W a = w x a and z_i = e_ijk V_jm D_mk. (Differentiating F = V R and
     * asking that V' stay symmetric gives exactly this; the index order in
     * z fixes the sign.)
     */
    dealii::Tensor<2, 3>
    rotation_rate(const dealii::SymmetricTensor<2, 3> &D,
                  const dealii::Tensor<2, 3>          &W,
                  const dealii::Tensor<2, 3>          &V);

    /**
     * One step of the Flanagan-Taylor objective update (eq. 23-26) for a
     * velocity gradient @p L constant over @p dt: advances R (eq. 23) and
     * V (eq. 24-25) and returns the unrotated rate of deformation
     * d = R^T D R (eq. 26). Omega and V' are evaluated at the step midpoint
     * (explicit midpoint rule), which makes R and V second order in dt;
     * the R update is the Cayley form of eq. 23 and keeps R orthogonal.
     */
    dealii::SymmetricTensor<2, 3>
    flanagan_taylor_update(const dealii::Tensor<2, 3> &L,
                           const double                dt,
                           dealii::Tensor<2, 3>       &R,
                           dealii::Tensor<2, 3>       &V);

    /** Cayley rotation (I - h Omega)^-1 (I + h Omega) of a skew @p Omega,
     * in closed form. */
    dealii::Tensor<2, 3>
    cayley_rotation(const dealii::Tensor<2, 3> &Omega, const double h);
  } // namespace Materials
} // namespace perideal

#endif
