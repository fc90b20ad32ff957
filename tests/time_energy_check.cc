// The energy check's rules, from its definition (energy_check.h): growth is
// the balance above the lowest recorded balance, over the energy in play
// (the largest |kinetic| + |strain| + |external work| recorded, at least
// the floor); exceeded() records and stops above the tolerance; suspects()
// judges an estimate against half the tolerance and records nothing, so an
// estimate below the lowest balance cannot lower it.

#include <perideal/time_integration/energy_check.h>

#include "tests.h"

#include <cmath>
#include <limits>

using namespace perideal::TimeIntegration;

namespace
{
  EnergyBalance
  balance(const double kinetic, const double strain)
  {
    EnergyBalance b;
    b.kinetic = kinetic;
    b.strain  = strain;
    return b;
  }
} // namespace

int
main()
{
  perideal_tests::initlog();
  EnergyCheck check(0.01, 0.);
  // Nothing recorded yet: any estimate is suspect.
  perideal_tests::check(check.suspects(balance(100., 0.)),
                        "before any exact balance an estimate is suspect");
  perideal_tests::check(!check.exceeded(balance(100., 0.)),
                        "the first balance does not exceed");
  // Scale 100 J, lowest 100 J: half the tolerance is 0.5 J.
  perideal_tests::check(!check.suspects(balance(100.45, 0.)),
                        "0.45% up: no suspicion");
  perideal_tests::check(check.suspects(balance(100.55, 0.)),
                        "0.55% up: suspect");
  perideal_tests::check(
    check.suspects(balance(std::numeric_limits<double>::quiet_NaN(), 0.)),
    "a NaN estimate is suspect");
  // An estimate far below does not become the lowest value.
  check.suspects(balance(50., 0.));
  perideal_tests::check(!check.exceeded(balance(60., 40.)),
                        "exact balance equal to the lowest: no growth");
  perideal_tests::check(std::abs(check.relative_growth()) < 1e-15,
                        "suspects() recorded nothing");
  // Growth of 1.2 J over a scale of 101.2 J: 1.19% > 1%.
  perideal_tests::check(check.exceeded(balance(61.2, 40.)),
                        "1.19% up: exceeded");
  perideal_tests::check(std::abs(check.relative_growth() - 1.2 / 101.2) < 1e-14,
                        "growth = (total - lowest) / energy in play");
  // The check switched off never suspects.
  EnergyCheck off(0., 0.);
  off.exceeded(balance(1., 0.));
  perideal_tests::check(!off.suspects(balance(2., 0.)),
                        "tolerance 0: no suspicion");
}
