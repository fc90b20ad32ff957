// Flanagan-Taylor objective update for a prescribed F(t) = V(t) R(t) with
// both parts changing: V(t) = I + t A (A symmetric), R(t) a rotation about
// a fixed oblique axis through 80 degrees. The integrated R is compared
// with the rotation of the polar decomposition of F(T); the update is
// second order, so halving dt divides the error by about 4.

#include <perideal/materials/flanagan_taylor.h>

#include "tests.h"

using namespace dealii;
using namespace perideal;

namespace
{
  Tensor<2, 3>
  prescribed_F(const double t)
  {
    Tensor<1, 3> n({0.3, -0.5, 0.8});
    n /= n.norm();
    Tensor<2, 3> N;
    N[0][1]                  = -n[2];
    N[0][2]                  = n[1];
    N[1][0]                  = n[2];
    N[1][2]                  = -n[0];
    N[2][0]                  = -n[1];
    N[2][1]                  = n[0];
    const double       theta = 80. * M_PI / 180. * t;
    const Tensor<2, 3> I     = unit_symmetric_tensor<3>();
    const Tensor<2, 3> R =
      I + std::sin(theta) * N + (1 - std::cos(theta)) * N * N;
    Tensor<2, 3> A;
    A[0][0] = 0.20;
    A[1][1] = -0.10;
    A[2][2] = 0.05;
    A[0][1] = A[1][0] = 0.08;
    A[1][2] = A[2][1] = -0.06;
    return (I + t * A) * R;
  }

  double
  rotation_error(const unsigned int n_steps)
  {
    const double dt = 1. / n_steps;
    Tensor<2, 3> R, V;
    Materials::polar_decomposition(prescribed_F(0), R, V);
    for (unsigned int n = 0; n < n_steps; ++n)
      {
        const Tensor<2, 3> F0   = prescribed_F(n * dt),
                           F1   = prescribed_F((n + 1) * dt);
        const Tensor<2, 3> Fdot = (F1 - F0) / dt;
        const Tensor<2, 3> L    = Fdot * invert(0.5 * (F0 + F1));
        Materials::flanagan_taylor_update(L, dt, R, V);
      }
    Tensor<2, 3> R_exact, V_exact;
    Materials::polar_decomposition(prescribed_F(1), R_exact, V_exact);
    return (R - R_exact).norm();
  }
} // namespace

int
main()
{
  perideal_tests::initlog();
  const double e1 = rotation_error(20), e2 = rotation_error(40),
               e3 = rotation_error(80);
  std::cout << "errors " << e1 << " " << e2 << " " << e3 << ", ratios "
            << e1 / e2 << " " << e2 / e3 << std::endl;
  perideal_tests::check(e1 / e2 > 3.5 && e1 / e2 < 4.5 && e2 / e3 > 3.5 &&
                          e2 / e3 < 4.5,
                        "error ratio near 4 when dt halves (second order)",
                        std::to_string(e1 / e2) + " " +
                          std::to_string(e2 / e3));
  perideal_tests::check(e3 < 1e-3,
                        "rotation error small at 80 steps",
                        std::to_string(e3));
}
