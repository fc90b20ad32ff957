#include <perideal/time_integration/central_difference.h>

#include <deal.II/base/parallel.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace perideal
{
  namespace TimeIntegration
  {
    void
    kick_drift(const StateView &s, const double dt_kick, const double dt)
    {
      // v^{n+1/2} = v^{n-1/2} + dt_kick a^n, u^{n+1} = u^n + dt v^{n+1/2}
      // (eq. 12), a = f / m + b.
      dealii::parallel::apply_to_subranges(
        0u,
        s.n,
        [&](const unsigned int begin, const unsigned int end) {
          for (unsigned int i = begin; i < end; ++i)
            {
              s.velocity[i] += dt_kick * s.acceleration(i);
              s.displacement[i] += dt * s.velocity[i];
            }
        },
        3072);
    }



    double
    external_load_work(const StateView &s, const double dt)
    {
      double work = 0;
      if (s.applied_force)
        for (unsigned int i = 0; i < s.n; ++i)
          work += s.applied_force[i] * dt * s.velocity[i];
      if (s.body_acceleration)
        for (unsigned int i = 0; i < s.n; ++i)
          work += s.mass[i] * s.body_acceleration[i] * dt * s.velocity[i];
      return work;
    }



    namespace
    {
      /** The sum of kinetic_energy() with its options fixed, in four
       * partial sums: one chain of additions would take the adder's
       * latency per component. */
      template <bool body>
      double
      kinetic_sum(const StateView &s, const double dt)
      {
        double             e[4] = {0, 0, 0, 0};
        const unsigned int n4   = s.n - s.n % 4;
        auto               term = [&](const unsigned int i) {
          const double v = s.velocity[i];
          double       a = s.force[i] * s.inverse_mass[i];
          if (body)
            a += s.body_acceleration[i];
          // A prescribed component too: the reaction's work over the
          // coming step is counted when the condition acts (half of it
          // through this term).
          return 0.5 * s.mass[i] * v * (v + dt * a);
        };
        for (unsigned int i = 0; i < n4; i += 4)
          for (unsigned int j = 0; j < 4; ++j)
            e[j] += term(i + j);
        for (unsigned int i = n4; i < s.n; ++i)
          e[i - n4] += term(i);
        return (e[0] + e[1]) + (e[2] + e[3]);
      }
    } // namespace



    double
    kinetic_energy(const StateView &s, const double dt)
    {
      return s.body_acceleration ? kinetic_sum<true>(s, dt) :
                                   kinetic_sum<false>(s, dt);
    }



    namespace
    {
      /** |v|^2 of node @p k. */
      double
      speed_squared(const StateView &s, const unsigned int k)
      {
        double v2 = 0;
        for (unsigned int c = 0; c < 3; ++c)
          {
            const double v = s.velocity[s.component(k, c)];
            v2 += v * v;
          }
        return v2;
      }
    } // namespace



    FastestNode
    fastest_node(const StateView &s)
    {
      FastestNode fastest;
      double      vmax = 0;
      for (unsigned int k = 0; k < s.n_nodes; ++k)
        {
          const double v2 = speed_squared(s, k);
          // A NaN must win: it is what the check looks for.
          if (v2 > vmax || !std::isfinite(v2))
            {
              vmax         = std::isfinite(v2) ?
                               v2 :
                               std::numeric_limits<double>::infinity();
              fastest.node = k;
              if (!std::isfinite(v2))
                break;
            }
        }
      fastest.speed = std::sqrt(vmax);
      return fastest;
    }



    double
    max_finite_speed(const StateView &s)
    {
      // Four running maxima, for the latency of the comparison; NaN is
      // passed over (std::max keeps the first argument).
      double             vmax[4] = {0, 0, 0, 0};
      const unsigned int n4      = s.n_nodes - s.n_nodes % 4;
      for (unsigned int k = 0; k < n4; k += 4)
        for (unsigned int j = 0; j < 4; ++j)
          vmax[j] = std::max(vmax[j], speed_squared(s, k + j));
      for (unsigned int k = n4; k < s.n_nodes; ++k)
        vmax[0] = std::max(vmax[0], speed_squared(s, k));
      return std::sqrt(
        std::max(std::max(vmax[0], vmax[1]), std::max(vmax[2], vmax[3])));
    }
  } // namespace TimeIntegration
} // namespace perideal
