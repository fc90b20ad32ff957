#ifndef perideal_time_integration_central_difference_h
#define perideal_time_integration_central_difference_h

#include <perideal/time_integration/state_view.h>

namespace perideal
{
  namespace TimeIntegration
  {
    /**
     * The modified central difference of Warren et al. (2009), eq. 12, with
     * velocities at the half steps: v^{n+1/2} = v^{n-1/2} + dt_kick a^n,
     * u^{n+1} = u^n + dt v^{n+1/2}, a = f / m + b. With a constant step
     * dt_kick = dt; when the last step is shortened to reach the end time,
     * dt_kick = (dt_previous + dt) / 2.
     */
    void
    kick_drift(const StateView &state, const double dt_kick, const double dt);

    /**
     * The external loads' (f_applied + m b) . dt v over the step's
     * displacement (this process's components), tractions and body force
     * alike, with v the step's velocity after the boundary conditions (a
     * held component does not move). The time loop takes half of it with
     * the loads of the step's start and half with those of its end: the
     * trapezoid 1/2 (f^n + f^{n+1}) . (u^{n+1} - u^n), with which the
     * balance of a linear body is exact also under a load that grows (f^n
     * alone stopped a Q2 bar under a traction ramped from zero as unstable
     * at step 8).
     */
    double
    external_load_work(const StateView &state, const double dt);

    /**
     * Kinetic energy at the current step (this process's components),
     * m v^{n-1/2} . w^{n+1/2} / 2 with w^{n+1/2} = v^{n-1/2} + dt a^n the
     * velocity the next step of @p dt will compute from the current
     * forces, for a prescribed component too (before its condition resets
     * it): with the strain energy and the external work of
     * apply_prescribed_motion() it is the quantity the central difference
     * conserves for a linear undamped body.
     */
    double
    kinetic_energy(const StateView &state, const double dt);

    /** The fastest node of this process and its speed (m/s; infinity if
     * a velocity is not finite). */
    struct FastestNode
    {
      double       speed = 0;
      unsigned int node  = 0;
    };
    FastestNode
    fastest_node(const StateView &state);

    /** The largest finite node speed of this process [m/s] (what the
     * statistics report; a non-finite one is the stability check's). */
    double
    max_finite_speed(const StateView &state);
  } // namespace TimeIntegration
} // namespace perideal

#endif
