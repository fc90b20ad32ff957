#include <perideal/base/input_error.h>
#include <perideal/time_integration/prescribed_motion.h>

#include <deal.II/base/mpi.h>

#include <limits>
#include <sstream>

namespace perideal
{
  namespace TimeIntegration
  {
    void
    check_no_overlap(const std::vector<PrescribedComponents> &conditions,
                     const std::vector<std::string>          &names,
                     const unsigned int                       n,
                     const MPI_Comm                           comm)
    {
      // The first overlap here as later * size + earlier, then the least
      // of all processes.
      const unsigned int        none = std::numeric_limits<unsigned int>::max();
      std::vector<unsigned int> setter(n, none);
      unsigned int              first     = none;
      unsigned int              component = 0;
      for (unsigned int k = 0; k < conditions.size() && first == none; ++k)
        for (unsigned int e = 0; e < conditions[k].index.size(); ++e)
          {
            unsigned int &s = setter[conditions[k].index[e]];
            if (s != none && s != k)
              {
                first     = k * conditions.size() + s;
                component = conditions[k].component[e];
                break;
              }
            s = k;
          }
      const unsigned int all = dealii::Utilities::MPI::min(first, comm);
      if (all == none)
        return;
      const unsigned int later   = all / conditions.size(),
                         earlier = all % conditions.size();
      // The component, from the process that found the pair.
      const unsigned int component_of_all =
        dealii::Utilities::MPI::min(first == all ? component : 3u, comm);
      std::ostringstream message;
      message << "sets a component of nodes that " << names[earlier]
              << " sets too (component "
              << "xyz"[component_of_all]
              << "); a component of a node takes one condition (the later "
                 "one would win without a word)";
      throw InputError(names[later] + "/Components", message.str());
    }



    std::vector<std::uint8_t>
    prescribed_mask(const std::vector<PrescribedComponents> &conditions,
                    const unsigned int                       n)
    {
      std::vector<std::uint8_t> mask(n, 0);
      for (const auto &c : conditions)
        for (const unsigned int i : c.index)
          mask[i] = 1;
      return mask;
    }



    void
    apply_initial_prescribed_motion(
      const std::vector<PrescribedComponents> &conditions,
      const StateView                         &state,
      const double                             dt)
    {
      for (const auto &c : conditions)
        for (unsigned int k = 0; k < c.index.size(); ++k)
          {
            const unsigned int i = c.index[k];
            c.function->set_time(0);
            const double g0 = c.function->value(c.point[k], c.component[k]);
            if (!c.is_displacement)
              {
                state.velocity[i] = g0;
                continue;
              }
            state.displacement[i] = g0;
            c.function->set_time(dt);
            state.velocity[i] =
              (c.function->value(c.point[k], c.component[k]) - g0) / dt;
          }
    }



    double
    apply_prescribed_motion(const std::vector<PrescribedComponents> &conditions,
                            const StateView                         &state,
                            const double                             t,
                            const double                             dt,
                            const double                             dt_kick)
    {
      double work = 0;
      for (const auto &c : conditions)
        {
          // A velocity condition gives the mean velocity over the step, the
          // one the central difference uses.
          c.function->set_time(c.is_displacement ? t : t - 0.5 * dt);
          for (unsigned int k = 0; k < c.index.size(); ++k)
            {
              const unsigned int i = c.index[k];
              const double g = c.function->value(c.point[k], c.component[k]);
              double      &u = state.displacement[i];
              double      &v = state.velocity[i];
              const double v_free = v;
              const double u_old  = u - dt * v_free;
              const double v_new  = c.is_displacement ? (g - u_old) / dt : g;
              // v^{n-1/2}, before the kick of kick_drift().
              const double v_old = v_free - dt_kick * state.acceleration(i);
              // Work of the reaction impulse m (v_new - v_free) over the
              // mean velocity of the step's two halves.
              work += state.mass[i] * (v_new - v_free) * 0.5 * (v_old + v_new);
              v = v_new;
              u = c.is_displacement ? g : u_old + dt * v_new;
            }
        }
      return work;
    }
  } // namespace TimeIntegration
} // namespace perideal
