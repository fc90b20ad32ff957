// Von Mises plasticity at a material point in homogeneous uniaxial stress:
// the axial rate of deformation is prescribed and the lateral one found
// each step so that sigma_yy = sigma_zz = 0. Closed forms (linear isotropic
// hardening, sigma_y(ep) = sigma_y0 + H ep):
//  - perfect plasticity (H = 0): the von Mises stress equals sigma_y0;
//  - H > 0: sigma_xx = sigma_y0 + E H / (E + H) (eps - sigma_y0 / E) past
//    yield, and the equivalent plastic strain is (sigma_xx - sigma_y0)/H.

#include <perideal/materials/von_mises_plasticity.h>

#include "tests.h"

using namespace dealii;
using namespace perideal;

namespace
{
  /** Drive uniaxial stress to axial strain eps_end; return the state. */
  Materials::MaterialState
  uniaxial(const Materials::VonMisesPlasticity &model,
           const double                         eps_end,
           const unsigned int                   n_steps)
  {
    Materials::MaterialState state;
    const double             dt = 1e-6, rate = eps_end / (n_steps * dt);
    for (unsigned int n = 0; n < n_steps; ++n)
      {
        // Secant iteration on the lateral rate (sigma_yy is monotone in it).
        double a = -rate, b = 0.;
        auto   lateral_stress = [&](const double lateral) {
          Materials::MaterialState trial = state;
          SymmetricTensor<2, 3>    d;
          d[0][0] = rate;
          d[1][1] = d[2][2] = lateral;
          model.update_stress(d, dt, trial);
          return trial;
        };
        double fa = lateral_stress(a).stress[1][1],
               fb = lateral_stress(b).stress[1][1];
        for (unsigned int k = 0; k < 60 && std::abs(fb) > 1e-9 && fb != fa; ++k)
          {
            const double c = b - fb * (b - a) / (fb - fa);
            a              = b;
            fa             = fb;
            b              = c;
            fb             = lateral_stress(b).stress[1][1];
          }
        state = lateral_stress(b);
      }
    return state;
  }

  double
  von_mises(const SymmetricTensor<2, 3> &s)
  {
    const SymmetricTensor<2, 3> d = deviator(s);
    return std::sqrt(1.5 * (d * d));
  }
} // namespace

int
main()
{
  perideal_tests::initlog();
  const double E = 69e9, nu = 0.33, sy = 255e6;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu)),
               mu     = E / (2 * (1 + nu));

  {
    const Materials::VonMisesPlasticity perfect(lambda, mu, sy, 0);
    const auto   state = uniaxial(perfect, 3 * sy / E, 300);
    const double err   = std::abs(von_mises(state.stress) - sy) / sy;
    std::cout << "perfect plasticity: |sigma_vm - sigma_y| / sigma_y = " << err
              << std::endl;
    perideal_tests::check(err < 1e-6,
                          "perfect plasticity: von Mises stress = yield",
                          std::to_string(err));
    perideal_tests::check(std::abs(state.stress[1][1]) < 1e-6 * sy,
                          "lateral stress zero");
  }
  {
    const double                        H = 0.1 * E;
    const Materials::VonMisesPlasticity hardening(lambda, mu, sy, H);
    const double                        eps   = 4 * sy / E;
    const auto                          state = uniaxial(hardening, eps, 400);
    const double expected = sy + E * H / (E + H) * (eps - sy / E);
    const double err      = std::abs(state.stress[0][0] - expected) / expected;
    const double ep_err =
      std::abs(state.equivalent_plastic_strain - (expected - sy) / H) /
      ((expected - sy) / H);
    std::cout << "hardening: sigma_xx error " << err
              << ", plastic strain error " << ep_err << std::endl;
    perideal_tests::check(err < 1e-6,
                          "linear hardening: closed-form uniaxial stress",
                          std::to_string(err));
    perideal_tests::check(ep_err < 1e-6,
                          "linear hardening: closed-form plastic strain",
                          std::to_string(ep_err));
  }
}
