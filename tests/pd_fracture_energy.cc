// The critical stretch from a fracture energy (Damage/Critical stretch/
// Fracture energy) against the energy it must take to separate a body:
// the bonds of the bond-based micromodulus c = 18 K / (pi delta^4) that
// cross a plane, each stretched to s_c, hold w = c s_c^2 |xi| / 2 per pair
// of unit volumes, and per unit area of the plane
//   G = int_{|xi| <= delta, xi_z > 0} w(xi) xi_z dxi
// (a bond xi crosses the plane from the points within xi_z below it).
// The integral is taken here by Gauss quadrature in r and cos(theta) (the
// integrand is a polynomial in both: the rule is exact), not from the
// closed form: G must equal the G_c the critical stretch was made from.

#include <perideal/damage/bond_failure.h>

#include <deal.II/base/quadrature_lib.h>

#include "tests.h"

#include <cmath>
#include <iostream>

using namespace perideal;

namespace
{
  /** The energy per unit area of the bonds across a plane, each at
   * stretch @p s, for bulk modulus @p K and horizon @p delta. */
  double
  separation_energy(const double s, const double K, const double delta)
  {
    const double            c = 18 * K / (M_PI * std::pow(delta, 4));
    const dealii::QGauss<1> gauss(4);
    double                  G = 0;
    for (unsigned int a = 0; a < gauss.size(); ++a)
      for (unsigned int b = 0; b < gauss.size(); ++b)
        {
          const double r   = delta * gauss.point(a)[0];
          const double mu  = gauss.point(b)[0]; // cos(theta) in (0, 1)
          const double w   = 0.5 * c * s * s * r;
          const double jac = delta * r * r * 2 * M_PI; // dr, r^2 dmu dphi
          G += gauss.weight(a) * gauss.weight(b) * jac * w * r * mu;
        }
    return G;
  }
} // namespace



int
main()
{
  perideal_tests::initlog();
  // Aluminium of the paper's bars (K = E / (3 (1 - 2 nu))), a steel, and
  // a soft solid, each with a fracture energy and a horizon of its own.
  const double cases[3][3] = {{69e9 / (3 * (1 - 2 * 0.33)), 1.0e4, 7.737e-3},
                              {160e9, 4.0e4, 3.0e-3},
                              {2.0e9, 3.5e2, 1.0e-2}};
  double       worst       = 0;
  for (const auto &[K, G_c, delta] : cases)
    {
      const double s_c =
        Damage::critical_stretch_from_fracture_energy(G_c, K, delta);
      const double G = separation_energy(s_c, K, delta);
      std::cout << "K = " << K << " Pa, G_c = " << G_c
                << " J/m^2, delta = " << delta << " m: s_c = " << s_c
                << ", energy across a plane " << G << " J/m^2" << std::endl;
      worst = std::max(worst, std::abs(G - G_c) / G_c);
    }
  perideal_tests::check(worst < 1e-12,
                        "the bonds across a plane at the critical stretch "
                        "hold the fracture energy",
                        std::to_string(worst));
  return 0;
}
