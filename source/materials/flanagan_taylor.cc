#include <perideal/materials/flanagan_taylor.h>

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
      // z_i = e_ijk (V D)_jk
      Tensor<2, 3> VD;
      for (unsigned int j = 0; j < 3; ++j)
        for (unsigned int k = 0; k < 3; ++k)
          {
            double sum = 0;
            for (unsigned int m = 0; m < 3; ++m)
              sum += V[j][m] * D[m][k];
            VD[j][k] = sum;
          }
      const Tensor<1, 3> z(
        {VD[1][2] - VD[2][1], VD[2][0] - VD[0][2], VD[0][1] - VD[1][0]});
      const Tensor<2, 3> A =
        dealii::trace(V) * dealii::unit_symmetric_tensor<3>() - V;
      const Tensor<1, 3> omega = w + dealii::invert(A) * z;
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
      const Tensor<2, 3> I = dealii::unit_symmetric_tensor<3>();
      return dealii::invert(I - h * Omega) * (I + h * Omega);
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
