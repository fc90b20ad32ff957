// Blending profiles and the weight alpha(x) of the overlap. Expected
// values from the definitions:
// - p(0) = 0, p(1) = 1, p(1/2) = 1/2 (the profiles are odd about 1/2);
//   cubic: p' = 0 at both ends (C1); quintic: p' = p'' = 0 there (C2);
// - each derivative equals the central difference of the one below it
//   (h = 1e-5, error O(h^2) of the next derivative);
// - max |p'''| over [0, 1] from 10001 samples equals max_third_derivative():
//   12 (cubic), 60 (quintic);
// - alpha = 1 in the PD zone, 1 - p(d / L) at distance d < L, 0 beyond;
//   with two boxes the nearer one counts; an unknown profile is an input
//   error naming the parameter.

#include <perideal/base/input_error.h>
#include <perideal/coupling/blending.h>

#include "tests.h"

using namespace dealii;
using namespace perideal;

int
main()
{
  perideal_tests::initlog();
  using Coupling::Profile;
  const std::vector<std::pair<Profile, std::string>> profiles = {
    {Profile::linear, "linear"},
    {Profile::cubic, "cubic"},
    {Profile::quintic, "quintic"}};
  for (const auto &[profile, name] : profiles)
    {
      auto p = [&](const double s, const unsigned int k) {
        return Coupling::profile_derivative(profile, s, k);
      };
      const unsigned int smooth = profile == Profile::linear ? 0 :
                                  profile == Profile::cubic  ? 1 :
                                                               2;
      bool ends = p(0, 0) == 0 && p(1, 0) == 1 && p(0.5, 0) == 0.5;
      for (unsigned int k = 1; k <= smooth; ++k)
        ends = ends && std::abs(p(0, k)) < 1e-14 && std::abs(p(1, k)) < 1e-14;
      perideal_tests::check(ends,
                            name + ": end values and C" +
                              std::to_string(smooth) + " ends");

      double       worst = 0;
      const double h     = 1e-5;
      for (unsigned int k = 1; k <= 3; ++k)
        for (double s = 0.05; s < 1; s += 0.1)
          worst =
            std::max(worst,
                     std::abs((p(s + h, k - 1) - p(s - h, k - 1)) / (2 * h) -
                              p(s, k)));
      perideal_tests::check(worst < 1e-6,
                            name + ": derivatives agree with differences",
                            std::to_string(worst));

      double max3 = 0;
      for (unsigned int i = 0; i <= 10000; ++i)
        max3 = std::max(max3, std::abs(p(i / 10000., 3)));
      perideal_tests::check(
        std::abs(max3 - Coupling::max_third_derivative(profile)) < 1e-9,
        name + ": max |p'''| = " + perideal_tests::to_string(max3));
    }

  const std::vector<BoundingBox<3>> zone = {
    BoundingBox<3>({Point<3>(0, 0, 0), Point<3>(1, 1, 1)}),
    BoundingBox<3>({Point<3>(3, 0, 0), Point<3>(4, 1, 1)})};
  const double                   L = 0.4;
  const Coupling::BlendingWeight alpha(zone, L, Profile::quintic);
  auto                           p = [](const double s) {
    return Coupling::profile_derivative(Profile::quintic, s);
  };
  bool ok = alpha.value(Point<3>(0.5, 0.5, 0.5)) == 1 &&
            alpha.value(Point<3>(1, 0.5, 0.5)) == 1 &&
            alpha.value(Point<3>(1 + L, 0.5, 0.5)) < 1e-15 &&
            alpha.value(Point<3>(1 + 1.001 * L, 0.5, 0.5)) == 0 &&
            alpha.value(Point<3>(2, 0.5, 0.5)) == 0;
  // Along x, corner region (distance in 2D) and next to the second box.
  ok =
    ok &&
    std::abs(alpha.value(Point<3>(1.1, 0.5, 0.5)) - (1 - p(0.1 / L))) < 1e-15 &&
    std::abs(alpha.value(Point<3>(1.1, 1.2, 0.5)) -
             (1 - p(std::sqrt(0.05) / L))) < 1e-15 &&
    std::abs(alpha.value(Point<3>(2.7, 0.5, 0.5)) - (1 - p(0.3 / L))) < 1e-15;
  perideal_tests::check(ok,
                        "alpha: 1 in the zone, 1 - p(d/L) in the overlap, 0 "
                        "beyond, the nearer box counts");
  bool monotone = true;
  for (double x = 1; x < 1.5; x += 0.01)
    monotone = monotone && alpha.value(Point<3>(x + 0.01, 0.5, 0.5)) <=
                             alpha.value(Point<3>(x, 0.5, 0.5));
  perideal_tests::check(monotone,
                        "alpha falls monotonically across the overlap");

  std::string error;
  try
    {
      Coupling::parse_profile("sextic", "Coupling/Blending profile");
    }
  catch (const InputError &e)
    {
      error = e.what();
    }
  perideal_tests::check(error.find("Coupling/Blending profile") !=
                            std::string::npos &&
                          error.find("linear, cubic, quintic") !=
                            std::string::npos,
                        "unknown profile: error naming the parameter",
                        error);
}
