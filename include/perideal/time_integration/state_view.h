#ifndef perideal_time_integration_state_view_h
#define perideal_time_integration_state_view_h

#include <array>
#include <cstdint>

namespace perideal
{
  namespace TimeIntegration
  {
    /**
     * The unknowns of a region as the integrator sees them: n scalar
     * components, three per node, each with its displacement, velocity,
     * nodal force and lumped mass. Every region uses this one convention,
     * a = f / m + b with f in N, m in kg and b in m/s^2: a peridynamic node
     * of volume V has f = V f_density and m = rho V, a finite element
     * degree of freedom its assembled force and lumped mass. The arrays
     * belong to the region; the view only points into them.
     */
    struct StateView
    {
      /** Owned scalar unknowns. */
      unsigned int n            = 0;
      double      *displacement = nullptr;
      double      *velocity     = nullptr;
      /** Total nodal force [N]: internal plus applied tractions. */
      const double *force = nullptr;
      /** Lumped mass [kg]; 0 on components a constraint sets (hanging
       * nodes), which then also have inverse_mass 0. */
      const double *mass         = nullptr;
      const double *inverse_mass = nullptr;
      /** Body force per unit mass at the state's time [m/s^2], or
       * nullptr if the scene has none. */
      const double *body_acceleration = nullptr;
      /** The applied (traction) part of force, for the external work, or
       * nullptr if there is none. */
      const double *applied_force = nullptr;
      /** 1 where a boundary condition prescribes the component. */
      const std::uint8_t *prescribed = nullptr;

      /** Nodes: the components of node k are node_components[k], or
       * 3k, 3k + 1, 3k + 2 if node_components is nullptr. */
      unsigned int                       n_nodes         = 0;
      const std::array<unsigned int, 3> *node_components = nullptr;

      /** a = f / m + b of component @p i: the kick's acceleration. */
      double
      acceleration(const unsigned int i) const
      {
        double a = force[i] * inverse_mass[i];
        if (body_acceleration)
          a += body_acceleration[i];
        return a;
      }

      /** Component @p c of node @p k. */
      unsigned int
      component(const unsigned int k, const unsigned int c) const
      {
        return node_components ? node_components[k][c] : 3 * k + c;
      }
    };
  } // namespace TimeIntegration
} // namespace perideal

#endif
