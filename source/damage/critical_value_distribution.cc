#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/damage/critical_value_distribution.h>

#include <algorithm>
#include <cmath>

namespace perideal
{
  namespace Damage
  {
    namespace
    {
      /** SplitMix64 finaliser: a good 64-bit mixing function. */
      std::uint64_t
      mix(std::uint64_t z)
      {
        z += 0x9e3779b97f4a7c15ULL;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        return z ^ (z >> 31);
      }
    } // namespace



    void
    CriticalValueDistribution::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      const CriticalValueDistribution defaults;
      prm.declare_entry("Distribution",
                        defaults.kind,
                        Selection("constant|normal|weibull"),
                        "Per-bond critical values: constant; normal (mean, "
                        "coefficient of variation, truncated below at "
                        "Minimum); weibull (Critical value is the scale, "
                        "Weibull modulus the shape).");
      prm.declare_entry("Critical value",
                        Base::to_string(defaults.mean),
                        Double(),
                        "Constant value, normal mean, or Weibull scale; > 0.");
      prm.declare_entry("Coefficient of variation",
                        Base::to_string(defaults.coefficient_of_variation),
                        Double(),
                        "Standard deviation over mean (normal), >= 0.");
      prm.declare_entry("Minimum",
                        Base::to_string(defaults.minimum),
                        Double(),
                        "Truncation of the normal distribution: values are "
                        "drawn again until above it; 0 means 1e-3 of the "
                        "mean.");
      prm.declare_entry("Weibull modulus",
                        Base::to_string(defaults.weibull_modulus),
                        Double(),
                        "Shape parameter k of the Weibull distribution, > 0.");
    }



    void
    CriticalValueDistribution::parse_parameters(dealii::ParameterHandler &prm,
                                                const std::string        &path)
    {
      kind                     = prm.get("Distribution");
      mean                     = prm.get_double("Critical value");
      coefficient_of_variation = prm.get_double("Coefficient of variation");
      minimum                  = prm.get_double("Minimum");
      weibull_modulus          = prm.get_double("Weibull modulus");
      require(mean > 0, path + "/Critical value", "must be positive");
      require(coefficient_of_variation >= 0,
              path + "/Coefficient of variation",
              "must not be negative");
      require(minimum >= 0 && minimum < mean,
              path + "/Minimum",
              "must lie in [0, Critical value)");
      require(weibull_modulus > 0,
              path + "/Weibull modulus",
              "must be positive");
      if (minimum == 0)
        minimum = 1e-3 * mean;
    }



    double
    CriticalValueDistribution::uniform(const std::uint64_t lo,
                                       const std::uint64_t hi,
                                       const std::uint64_t counter) const
    {
      const std::uint64_t h =
        mix(mix(mix(mix(seed) ^ stream) ^ lo) ^ (hi + (counter << 40)));
      // 53 random bits, shifted off 0 so that logarithms stay finite.
      return (static_cast<double>(h >> 11) + 0.5) * (1.0 / 9007199254740992.0);
    }



    double
    CriticalValueDistribution::value(const std::uint64_t a,
                                     const std::uint64_t b) const
    {
      const std::uint64_t lo = std::min(a, b), hi = std::max(a, b);
      if (kind == "constant")
        return mean;
      if (kind == "weibull")
        return mean *
               std::pow(-std::log(uniform(lo, hi, 0)), 1. / weibull_modulus);
      // Normal by Box-Muller, drawn again below the truncation.
      for (std::uint64_t k = 0;; k += 2)
        {
          const double u1 = uniform(lo, hi, k), u2 = uniform(lo, hi, k + 1);
          const double z =
            std::sqrt(-2. * std::log(u1)) * std::cos(2. * M_PI * u2);
          const double value = mean * (1. + coefficient_of_variation * z);
          if (value > minimum)
            return value;
        }
    }



    double
    CriticalValueDistribution::lower_bound() const
    {
      if (kind == "constant")
        return mean;
      if (kind == "normal")
        return minimum;
      return 0;
    }



    double
    CriticalValueDistribution::requested_mean() const
    {
      if (kind == "weibull")
        return mean * std::tgamma(1. + 1. / weibull_modulus);
      return mean;
    }
  } // namespace Damage
} // namespace perideal
