#ifndef perideal_damage_critical_value_distribution_h
#define perideal_damage_critical_value_distribution_h

#include <deal.II/base/parameter_handler.h>

#include <cstdint>
#include <string>

namespace perideal
{
  namespace Damage
  {
    /**
     * Statistically distributed critical value of a bond. The value of the
     * bond {a, b} depends only on the seed, the criterion and the two global
     * node identities (in either order): it is the same for any number of
     * processes or threads, any node order, and both directions of the
     * bond.
     */
    class CriticalValueDistribution
    {
    public:
      /** Declare the distribution entries in the current subsection. */
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /** Read them; @p path names the subsection in error messages. */
      void
      parse_parameters(dealii::ParameterHandler &prm, const std::string &path);

      /** The critical value of the bond between global nodes @p a, @p b. */
      double
      value(const std::uint64_t a, const std::uint64_t b) const;

      /** Smallest value the distribution can return. */
      double
      lower_bound() const;

      /** The mean the parameters ask for (Weibull: scale Gamma(1 + 1/k)). */
      double
      requested_mean() const;

      std::string kind = "constant";
      /** Critical value: a strain or stretch of 1 % for every criterion. */
      double mean                     = 0.01;
      double coefficient_of_variation = 0.1;
      /** Normal truncation; 0 asks for 1e-3 of the mean (set when parsed). */
      double        minimum         = 0;
      double        weibull_modulus = 10;
      std::uint64_t seed            = 1;
      /** Distinguishes the draws of different criteria. */
      std::uint64_t stream = 0;

    private:
      /** A uniform number in (0, 1) from the bond and a counter. */
      double
      uniform(const std::uint64_t lo,
              const std::uint64_t hi,
              const std::uint64_t counter) const;
    };
  } // namespace Damage
} // namespace perideal

#endif
