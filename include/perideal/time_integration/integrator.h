#ifndef perideal_time_integration_integrator_h
#define perideal_time_integration_integrator_h

#include <perideal/time_integration/energy_check.h>
#include <perideal/time_integration/region.h>
#include <perideal/time_integration/stability.h>

#include <deal.II/base/mpi.h>

#include <vector>

namespace perideal
{
  namespace TimeIntegration
  {
    /**
     * One explicit step of every region, in the order of the data flow:
     * body force, kick and drift (central_difference.h), prescribed motion,
     * configuration, stability, kinematics, stress update, bond failure,
     * forces. Every region goes through the same update; the time loop
     * owns time, step size and output. Links between regions act right
     * after their source's configuration (the follower's slaved nodes get
     * their motion) and after all forces (those nodes' forces go back), so
     * a source must come before its follower in the list of regions.
     */
    class Integrator
    {
    public:
      Integrator(const std::vector<Region *> &regions,
                 const MPI_Comm               comm  = MPI_COMM_WORLD,
                 const std::vector<Link *>   &links = {});

      /** Initial conditions, prescribed values and the forces at t = 0
       * for a run with steps of @p dt. */
      void
      initialize(const double dt);

      /** After a restart replaced the regions' state at @p time: the
       * configuration of the loaded unknowns (ghosts, constraints, slaved
       * nodes) and the body force of that time, with @p previous_dt the
       * step that led to it. */
      void
      resume(const double time, const double previous_dt);

      /**
       * Advance every region from @p time by @p dt. The kick uses the mean
       * of the previous step and @p dt, which is @p dt except when the
       * last step is shortened. The body force of each region is that of
       * @p time on entry and that of @p time + @p dt on return. Returns the
       * stability report of the state reached.
       */
      StabilityReport
      advance(const double time, const double dt);

      /** Kinetic energy of @p region at the current step for a next step
       * of @p dt (collective): the sum energy_balance() made at this step
       * if it was asked for the same @p dt, else a pass of its own. */
      double
      kinetic_energy(Region &region, const double dt) const;

      /** Kinetic and strain energy and external work of all regions at
       * the current step for a next step of @p dt (collective; the strain
       * energy as Region::strain_energy() gives it, or with @p estimate as
       * Region::strain_energy_estimate() does). */
      EnergyBalance
      energy_balance(const double dt, const bool estimate = false) const;

      /** Components of all regions that no boundary condition prescribes
       * (collective): with none, the motion is imposed and cannot become
       * unstable. */
      unsigned long
      n_free_components() const;

      /** Mass of @p region [kg] (collective). */
      double
      total_mass(Region &region) const;

      /** The step that advance() makes next ends at an output step, or
       * the energy check needs it: every region may evaluate its strain
       * energy with the forces (with @p exact false, the estimate for the
       * check's steps between its exact balances). */
      void
      request_strain_energy(const bool exact = true);

      /** The step that advance() makes next tests every bond of every
       * region (see Region::request_complete_failure_check()). */
      void
      request_complete_failure_check();

      /** Work of body force, applied forces and reactions on @p region so
       * far (collective). */
      double
      external_work(const Region &region) const;

      const std::vector<Region *> &
      get_regions() const
      {
        return regions;
      }

      MPI_Comm
      get_communicator() const
      {
        return comm;
      }

    private:
      /** Every region's configuration, each followed by the links whose
       * source it is. */
      void
      update_configuration();

      std::vector<Region *> regions;
      std::vector<Link *>   links;
      MPI_Comm              comm;
      double                previous_dt = 0;
      /** Per region, this process's kinetic energy as energy_balance()
       * found it for a next step of kinetic_dt; invalid (kinetic_dt < 0)
       * once the state changes. */
      mutable std::vector<double> local_kinetic;
      mutable double              kinetic_dt = -1;
    };
  } // namespace TimeIntegration
} // namespace perideal

#endif
