#ifndef perideal_time_integration_prescribed_motion_h
#define perideal_time_integration_prescribed_motion_h

#include <perideal/time_integration/state_view.h>

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>

#include <mpi.h>

#include <cstdint>
#include <string>
#include <vector>

namespace perideal
{
  namespace TimeIntegration
  {
    /**
     * The share of one boundary condition in a region: the components it
     * prescribes (indices into the region's StateView), their vector
     * component and reference position, and the function of x, y, z, t
     * that gives the prescribed displacement or velocity there.
     */
    struct PrescribedComponents
    {
      bool                          is_displacement = true;
      dealii::Function<3>          *function        = nullptr;
      std::vector<unsigned int>     index;
      std::vector<std::uint8_t>     component;
      std::vector<dealii::Point<3>> point;

      /** Add component @p c at @p x as unknown @p i. */
      void
      add(const unsigned int i, const unsigned int c, const dealii::Point<3> &x)
      {
        index.push_back(i);
        component.push_back(static_cast<std::uint8_t>(c));
        point.push_back(x);
      }
    };

    /**
     * Throw an InputError naming the later condition's Components if two of
     * @p conditions set the same one of the @p n unknowns (collective over
     * @p comm: the first such pair over all processes); @p names are the
     * conditions' subsections. The time integration would take the later
     * condition's value without a word.
     */
    void
    check_no_overlap(const std::vector<PrescribedComponents> &conditions,
                     const std::vector<std::string>          &names,
                     const unsigned int                       n,
                     const MPI_Comm                           comm);

    /** 1 for every component of @p n that one of @p conditions sets. */
    std::vector<std::uint8_t>
    prescribed_mask(const std::vector<PrescribedComponents> &conditions,
                    const unsigned int                       n);

    /**
     * The prescribed values at t = 0: a displacement condition sets u and
     * the initial velocity to its rate over the first step
     * (g(dt) - g(0)) / dt, so that the initial state agrees with the
     * motion the condition imposes (in every region alike: the finite
     * elements kept the initial velocity, so a coupled body started half
     * at rest); a velocity condition sets v.
     */
    void
    apply_initial_prescribed_motion(
      const std::vector<PrescribedComponents> &conditions,
      const StateView                         &state,
      const double                             dt);

    /**
     * After the drift to time @p t over a step of @p dt: a displacement
     * condition sets u = g(t) and the step's velocity (g(t) - u^n) / dt, a
     * velocity condition the step's mean velocity g(t - dt/2) and the
     * displacement that goes with it. Returns the work of the reaction
     * impulses J = m (v_new - v_free) of the kick of @p dt_kick, each
     * times the mean of the component's velocity before the kick and
     * after the condition, J (v^{n-1/2} + v^{n+1/2}) / 2: with the kinetic
     * energy of kinetic_energy() the balance of a linear body is then
     * exact, also where the reaction grows from step to step (the
     * impulse times v^{n+1/2} alone misses half of the last step's
     * reaction work, 50% of the work after two steps of a pull from
     * rest).
     */
    double
    apply_prescribed_motion(const std::vector<PrescribedComponents> &conditions,
                            const StateView                         &state,
                            const double                             t,
                            const double                             dt,
                            const double                             dt_kick);
  } // namespace TimeIntegration
} // namespace perideal

#endif
