#include <perideal/time_integration/central_difference.h>

#include <deal.II/base/parallel.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace perideal
{
  namespace TimeIntegration
  {
    double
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
              double a = s.force[i] * s.inverse_mass[i];
              if (s.body_acceleration)
                a += s.body_acceleration[i];
              s.velocity[i] += dt_kick * a;
              s.displacement[i] += dt * s.velocity[i];
            }
        },
        3072);
      // Work of the body and applied forces over dt v^{n+1/2}.
      double work = 0;
      if (s.body_acceleration)
        for (unsigned int i = 0; i < s.n; ++i)
          work += s.mass[i] * s.body_acceleration[i] * dt * s.velocity[i];
      if (s.applied_force)
        for (unsigned int i = 0; i < s.n; ++i)
          work += s.applied_force[i] * dt * s.velocity[i];
      return work;
    }



    double
    kinetic_energy(const StateView &s, const double dt)
    {
      double e = 0;
      for (unsigned int i = 0; i < s.n; ++i)
        {
          const double v = s.velocity[i];
          double       next =
            v + dt * (s.force[i] * s.inverse_mass[i] +
                      (s.body_acceleration ? s.body_acceleration[i] : 0.));
          if (s.prescribed && s.prescribed[i])
            next = v;
          e += 0.5 * s.mass[i] * v * next;
        }
      return e;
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
      double vmax = 0;
      for (unsigned int k = 0; k < s.n_nodes; ++k)
        vmax = std::max(vmax, speed_squared(s, k)); // NaN is passed over
      return std::sqrt(vmax);
    }
  } // namespace TimeIntegration
} // namespace perideal
