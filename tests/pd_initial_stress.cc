// An initial displacement means the same in both models: the body is
// displaced from its stress-free reference and carries the stress of that
// strain from t = 0. The peridynamic nodes had kept a zero stress (the
// rate form integrates from zero), while the finite elements gave C : eps
// at once, and a coupled scene had a stress jump at the PD zone.
//
// u = A x with a general A (stretch, shear and rotation, |A| ~ 3e-4), at
// rest, on the velocity-gradient bars of prm/ (von Mises far below yield):
// 1. PD: the rate form integrated along the pure stretch from I to U gives
//    the Cauchy stress R (C : ln U) R^T, F = I + A = R U, at every probe to
//    1e-9 of |sigma| (F is exact for an affine field; the sixteen
//    midpoint steps err by some e^2/6000);
// 2. FE, linear law: sigma = C : sym(A) at every probe, to 1e-9;
// 3. the two differ by O(|A|) of the stress, less than 1e-3 of |sigma| (a
//    zero PD stress would miss by all of it).

#include <deal.II/base/mpi.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include "tests.h"

#include <cmath>
#include <iostream>

using namespace dealii;

namespace
{
  const double E = 69e9, nu = 0.33;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)),
               mu     = E / (2 * (1 + nu));

  SymmetricTensor<2, 3>
  linear_law(const SymmetricTensor<2, 3> &e)
  {
    return lambda * trace(e) * unit_symmetric_tensor<3>() + 2 * mu * e;
  }

  /** The largest |sigma_ij - expected_ij| over the probes at t = 0, as a
   * fraction of |expected|. */
  double
  worst_error(const std::vector<std::map<std::string, double>> &rows,
              const SymmetricTensor<2, 3>                      &expected)
  {
    const char  *names[3][3] = {{"sigma_xx", "sigma_xy", "sigma_xz"},
                                {"sigma_xy", "sigma_yy", "sigma_yz"},
                                {"sigma_xz", "sigma_yz", "sigma_zz"}};
    double       worst       = 0;
    unsigned int n           = 0;
    for (const auto &row : rows)
      if (row.at("time") == 0)
        {
          ++n;
          for (unsigned int a = 0; a < 3; ++a)
            for (unsigned int b = 0; b < 3; ++b)
              worst =
                std::max(worst, std::abs(row.at(names[a][b]) - expected[a][b]));
        }
    return n == 3 ? worst / expected.norm() : 1e300;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();

  Tensor<2, 3> A;
  A[0][0] = 1e-4;
  A[0][1] = 2e-4;
  A[1][0] = -1e-4;
  A[1][1] = -3e-5;
  A[2][2] = 5e-5;
  A[0][2] = 4e-5;
  const std::string displacement =
    "1e-4*x + 2e-4*y + 4e-5*z; -1e-4*x - 3e-5*y; 5e-5*z";

  // R (C : ln U) R^T from F = I + A = R U.
  const Tensor<2, 3>          F     = unit_symmetric_tensor<3>() + A;
  const SymmetricTensor<2, 3> C     = symmetrize(transpose(F) * F);
  const auto                  eigen = eigenvectors(C);
  SymmetricTensor<2, 3>       log_U;
  Tensor<2, 3>                U;
  for (const auto &[c, n] : eigen)
    {
      log_U += 0.5 * std::log(c) * symmetrize(outer_product(n, n));
      U += std::sqrt(c) * outer_product(n, n);
    }
  const Tensor<2, 3>          R = F * invert(U);
  const SymmetricTensor<2, 3> pd_expected =
    symmetrize(R * Tensor<2, 3>(linear_law(log_U)) * transpose(R));
  const SymmetricTensor<2, 3> fe_expected = linear_law(symmetrize(A));

  const std::string prm_dir = std::string(SOURCE_DIR) + "/../prm/";
  const std::vector<std::pair<std::string, std::string>> common = {
    {"Initial conditions/Displacement", displacement},
    {"Initial conditions/Velocity", "0; 0; 0"},
    {"Simulation/End time", "5e-8"},
    {"Output/Interval", "5e-8"}};

  auto run = [&](const std::string &file, const std::string &directory) {
    auto overrides = common;
    overrides.push_back({"Output/Directory", directory});
    const int code =
      perideal_tests::run_scene_quietly(prm_dir + file, overrides);
    perideal_tests::check(code == 0, directory + ": run completes");
    return perideal_tests::read_csv(directory + "/probes.csv");
  };
  const auto pd = run("velocity_gradient_bar.prm", "pd");
  const auto fe = run("fem_velocity_gradient_bar.prm", "fe");

  const double pd_error = worst_error(pd, pd_expected);
  const double fe_error = worst_error(fe, fe_expected);
  const double between  = worst_error(pd, fe_expected);
  std::cout << "PD against R (C : ln U) R^T: " << pd_error
            << "; FE against C : sym(A): " << fe_error
            << "; PD against C : sym(A): " << between << std::endl;
  perideal_tests::check(pd_error <= 1e-9,
                        "PD: the stress of the initial displacement is "
                        "R (C : ln U) R^T");
  perideal_tests::check(fe_error <= 1e-9,
                        "FE: the stress of the initial displacement is "
                        "C : sym(grad u)");
  perideal_tests::check(between <= 1e-3,
                        "PD and FE agree to the order of the strain");
}
