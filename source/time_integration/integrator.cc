#include <perideal/time_integration/central_difference.h>
#include <perideal/time_integration/integrator.h>

#include <algorithm>

namespace perideal
{
  namespace TimeIntegration
  {
    Integrator::Integrator(const std::vector<Region *> &regions,
                           const MPI_Comm               comm,
                           const std::vector<Link *>   &links)
      : regions(regions)
      , links(links)
      , comm(comm)
    {}



    void
    Integrator::update_configuration()
    {
      for (Region *region : regions)
        {
          region->update_configuration();
          for (Link *link : links)
            if (&link->source() == region)
              link->impose_motion();
        }
    }



    void
    Integrator::initialize(const double dt)
    {
      for (Region *region : regions)
        {
          region->set_initial_conditions();
          region->evaluate_body_force(0.);
          apply_initial_prescribed_motion(region->prescribed_motion(),
                                          region->state(),
                                          dt);
          region->local_external_work = 0;
        }
      update_configuration();
      for (Region *region : regions)
        region->initialize_forces();
      for (Link *link : links)
        link->transfer_forces();
      previous_dt = dt;
      kinetic_dt  = -1; // the state changed
    }



    void
    Integrator::resume(const double time, const double dt)
    {
      for (Region *region : regions)
        region->evaluate_body_force(time);
      update_configuration();
      previous_dt = dt;
      kinetic_dt  = -1; // the state changed
    }



    StabilityReport
    Integrator::advance(const double time, const double dt)
    {
      const double dt_kick = 0.5 * (previous_dt + dt);
      for (Region *region : regions)
        kick_drift(region->state(), dt_kick, dt);
      for (Region *region : regions)
        region->local_external_work += apply_prescribed_motion(
          region->prescribed_motion(), region->state(), time + dt, dt, dt_kick);
      // The loads' work by the trapezoid: half with the tractions and body
      // force of t now, half with those of t + dt once they are known.
      for (Region *region : regions)
        region->local_external_work +=
          0.5 * external_load_work(region->state(), dt);
      update_configuration();
      const StabilityReport report = check_stability(regions, comm);
      for (Region *region : regions)
        region->compute_kinematics();
      for (Region *region : regions)
        region->update_stresses(dt);
      for (Region *region : regions)
        region->break_bonds();
      for (Region *region : regions)
        region->compute_forces(time + dt);
      for (Link *link : links)
        link->transfer_forces();
      // The state at t + dt is whole with its body force: the kinetic
      // energy and the next kick use a^{n+1} = f^{n+1} / m + b^{n+1}.
      for (Region *region : regions)
        region->evaluate_body_force(time + dt);
      for (Region *region : regions)
        region->local_external_work +=
          0.5 * external_load_work(region->state(), dt);
      previous_dt = dt;
      kinetic_dt  = -1; // the state changed
      return report;
    }



    double
    Integrator::kinetic_energy(Region &region, const double dt) const
    {
      double     local = 0;
      const auto r =
        std::find(regions.begin(), regions.end(), &region) - regions.begin();
      if (dt == kinetic_dt && r < static_cast<long>(local_kinetic.size()))
        local = local_kinetic[r];
      else
        local = TimeIntegration::kinetic_energy(region.state(), dt);
      return dealii::Utilities::MPI::sum(local, comm);
    }



    EnergyBalance
    Integrator::energy_balance(const double dt, const bool estimate) const
    {
      EnergyBalance balance;
      local_kinetic.resize(regions.size());
      for (unsigned int r = 0; r < regions.size(); ++r)
        {
          local_kinetic[r] =
            TimeIntegration::kinetic_energy(regions[r]->state(), dt);
          balance.kinetic += local_kinetic[r];
          balance.external_work += regions[r]->local_external_work;
        }
      kinetic_dt = dt;
      // One reduction for the local parts; strain_energy() sums itself.
      const double local[2] = {balance.kinetic, balance.external_work};
      double       global[2];
      dealii::Utilities::MPI::sum(dealii::ArrayView<const double>(local, 2),
                                  comm,
                                  dealii::ArrayView<double>(global, 2));
      balance.kinetic       = global[0];
      balance.external_work = global[1];
      for (Region *region : regions)
        balance.strain +=
          estimate ? region->strain_energy_estimate() : region->strain_energy();
      return balance;
    }



    unsigned long
    Integrator::n_free_components() const
    {
      unsigned long n = 0;
      for (Region *region : regions)
        {
          const StateView s = region->state();
          for (unsigned int i = 0; i < s.n; ++i)
            n += (s.prescribed == nullptr || s.prescribed[i] == 0);
        }
      return dealii::Utilities::MPI::sum(n, comm);
    }



    double
    Integrator::total_mass(Region &region) const
    {
      const StateView s = region.state();
      double          m = 0;
      for (unsigned int i = 0; i < s.n; ++i)
        m += s.mass[i];
      // Each node's mass is held once per component.
      return dealii::Utilities::MPI::sum(m, comm) / 3.;
    }



    void
    Integrator::request_strain_energy(const bool exact)
    {
      for (Region *region : regions)
        region->request_strain_energy(exact);
    }



    void
    Integrator::request_complete_failure_check()
    {
      for (Region *region : regions)
        region->request_complete_failure_check();
    }



    double
    Integrator::external_work(const Region &region) const
    {
      return dealii::Utilities::MPI::sum(region.local_external_work, comm);
    }
  } // namespace TimeIntegration
} // namespace perideal
