#include <perideal/time_integration/energy_check.h>

#include <algorithm>
#include <cmath>

namespace perideal
{
  namespace TimeIntegration
  {
    EnergyCheck::EnergyCheck(const double tolerance, const double minimum_scale)
      : tolerance(tolerance)
      , scale(minimum_scale)
    {}



    double
    EnergyCheck::minimum_scale(const std::vector<double> &masses,
                               const std::vector<double> &wave_speeds)
    {
      double e = 0;
      for (unsigned int r = 0; r < masses.size(); ++r)
        e += 0.5 * masses[r] * std::pow(1e-6 * wave_speeds[r], 2);
      return e;
    }



    bool
    EnergyCheck::exceeded(const EnergyBalance &balance)
    {
      const double total = balance.total();
      if (!std::isfinite(total))
        {
          growth = std::numeric_limits<double>::infinity();
          return active();
        }
      scale  = std::max(scale,
                       std::abs(balance.kinetic) + std::abs(balance.strain) +
                         std::abs(balance.external_work));
      lowest = std::min(lowest, total);
      growth = scale > 0 ? (total - lowest) / scale : 0.;
      return active() && growth > tolerance;
    }



    bool
    EnergyCheck::suspects(const EnergyBalance &estimate) const
    {
      const double total = estimate.total();
      if (!std::isfinite(total))
        return active();
      if (!(lowest < std::numeric_limits<double>::max()))
        return active(); // nothing recorded yet
      const double s =
        std::max(scale,
                 std::abs(estimate.kinetic) + std::abs(estimate.strain) +
                   std::abs(estimate.external_work));
      return active() && (total - lowest) > 0.5 * tolerance * s;
    }



    double
    EnergyCheck::relative_growth() const
    {
      return growth;
    }
  } // namespace TimeIntegration
} // namespace perideal
