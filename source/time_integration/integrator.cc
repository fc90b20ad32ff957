#include <perideal/time_integration/central_difference.h>
#include <perideal/time_integration/integrator.h>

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
          apply_initial_prescribed_motion(
            region->prescribed_motion(),
            region->state(),
            dt,
            region->consistent_initial_velocity());
          region->local_external_work = 0;
        }
      update_configuration();
      for (Region *region : regions)
        region->initialize_forces();
      for (Link *link : links)
        link->transfer_forces();
      previous_dt = dt;
    }



    StabilityReport
    Integrator::advance(const double time, const double dt)
    {
      const double dt_kick = 0.5 * (previous_dt + dt);
      for (Region *region : regions)
        region->evaluate_body_force(time);
      for (Region *region : regions)
        region->local_external_work += kick_drift(region->state(), dt_kick, dt);
      for (Region *region : regions)
        region->local_external_work += apply_prescribed_motion(
          region->prescribed_motion(), region->state(), time + dt, dt);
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
      previous_dt = dt;
      return report;
    }



    double
    Integrator::kinetic_energy(Region &region, const double dt) const
    {
      return dealii::Utilities::MPI::sum(
        TimeIntegration::kinetic_energy(region.state(), dt), comm);
    }



    void
    Integrator::request_strain_energy()
    {
      for (Region *region : regions)
        region->request_strain_energy();
    }



    double
    Integrator::external_work(const Region &region) const
    {
      return dealii::Utilities::MPI::sum(region.local_external_work, comm);
    }
  } // namespace TimeIntegration
} // namespace perideal
