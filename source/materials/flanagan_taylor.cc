#include <perideal/materials/flanagan_taylor.h>
#include <perideal/materials/stress_measures.h>

#include <Eigen/Dense>

namespace perideal
{
  namespace Materials
  {
    using dealii::SymmetricTensor;
    using dealii::Tensor;

    void
    polar_decomposition(const Tensor<2, 3> &F, Tensor<2, 3> &R, Tensor<2, 3> &V)
    {
      Eigen::Matrix3d f;
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          f(i, j) = F[i][j];
      // F = U S W^T, R = U W^T, V = U S U^T.
      const Eigen::JacobiSVD<Eigen::Matrix3d> svd(f,
                                                  Eigen::ComputeFullU |
                                                    Eigen::ComputeFullV);
      Eigen::Matrix3d                         u = svd.matrixU();
      Eigen::Matrix3d                         w = svd.matrixV();
      Eigen::Vector3d                         s = svd.singularValues();
      if ((u * w.transpose()).determinant() < 0)
        {
          u.col(2) *= -1;
          s(2) *= -1;
        }
      const Eigen::Matrix3d r = u * w.transpose();
      const Eigen::Matrix3d v = u * s.asDiagonal() * u.transpose();
      for (unsigned int i = 0; i < 3; ++i)
        for (unsigned int j = 0; j < 3; ++j)
          {
            R[i][j] = r(i, j);
            V[i][j] = 0.5 * (v(i, j) + v(j, i));
          }
    }



    Tensor<2, 3>
    rotation_rate(const SymmetricTensor<2, 3> &D,
                  const Tensor<2, 3>          &W,
                  const Tensor<2, 3>          &V)
    {
      // Axial vector of W: W a = w x a.
      const Tensor<1, 3> w({W[2][1], W[0][2], W[1][0]});
      // z_i = e_ijk (V D)_jk: only the off-diagonal entries of V D.
      auto VD = [&](const unsigned int j, const unsigned int k) {
        return V[j][0] * D[0][k] + V[j][1] * D[1][k] + V[j][2] * D[2][k];
      };
      const Tensor<1, 3> z(
        {VD(1, 2) - VD(2, 1), VD(2, 0) - VD(0, 2), VD(0, 1) - VD(1, 0)});
      // omega = w + A^-1 z with A = tr(V) I - V, A^-1 = cof(A)^T / det A.
      Tensor<2, 3> A   = -V;
      const double trV = dealii::trace(V);
      for (unsigned int d = 0; d < 3; ++d)
        A[d][d] += trV;
      const Tensor<2, 3> C = cofactor(A);
      const double       det_A =
        A[0][0] * C[0][0] + A[0][1] * C[0][1] + A[0][2] * C[0][2];
      const Tensor<1, 3> omega = w + (1. / det_A) * (z * C);
      Tensor<2, 3>       Omega;
      Omega[0][1] = -omega[2];
      Omega[1][0] = omega[2];
      Omega[0][2] = omega[1];
      Omega[2][0] = -omega[1];
      Omega[1][2] = -omega[0];
      Omega[2][1] = omega[0];
      return Omega;
    }



    Tensor<2, 3>
    cayley_rotation(const Tensor<2, 3> &Omega, const double h)
    {
      // For a skew Omega with axial vector w, Omega^2 = w w^T - |w|^2 I and
      // Omega^3 = -|w|^2 Omega, so that the Cayley transform is
      // I + 2 h (Omega + h Omega^2) / (1 + h^2 |w|^2): no inverse.
      const double w[3] = {Omega[2][1], Omega[0][2], Omega[1][0]};
      const double w2   = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
      const double c    = 2. * h / (1. + h * h * w2);
      Tensor<2, 3> Q;
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int b = 0; b < 3; ++b)
          Q[a][b] = (a == b ? 1. : 0.) +
                    c * (Omega[a][b] + h * (w[a] * w[b] - (a == b ? w2 : 0.)));
      return Q;
    }



    SymmetricTensor<2, 3>
    flanagan_taylor_update(const Tensor<2, 3> &L,
                           const double        dt,
                           Tensor<2, 3>       &R,
                           Tensor<2, 3>       &V)
    {
      const SymmetricTensor<2, 3> D = dealii::symmetrize(L);
      const Tensor<2, 3>          W = 0.5 * (L - dealii::transpose(L));

      // Eq. 24: V' = (D + W) V - V Omega, first at the start of the step,
      // then at the midpoint predicted from it.
      const Tensor<2, 3> Omega_0 = rotation_rate(D, W, V);
      const Tensor<2, 3> V_half  = V + 0.5 * dt * (L * V - V * Omega_0);
      const Tensor<2, 3> Omega   = rotation_rate(D, W, V_half);

      // Eq. 23 with the midpoint rotation rate; R at the midpoint rotates D.
      const Tensor<2, 3> R_half = cayley_rotation(Omega, 0.25 * dt) * R;
      R                         = cayley_rotation(Omega, 0.5 * dt) * R;
      V += dt * (L * V_half - V_half * Omega);
      V = dealii::symmetrize(V);

      // Eq. 26: unrotated rate of deformation.
      return dealii::symmetrize(dealii::transpose(R_half) * Tensor<2, 3>(D) *
                                R_half);
    }
  } // namespace Materials
} // namespace perideal
