#include <perideal/app/simulation.h>
#include <perideal/base/input_error.h>
#include <perideal/time_integration/central_difference.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace perideal
{
  namespace App
  {
    void
    Simulation::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Simulation");
      prm.declare_entry("Model",
                        "pd",
                        dealii::Patterns::Selection("pd|fem|coupled"),
                        "pd: the whole body is peridynamic (correspondence "
                        "model); fem: the whole body is finite elements; "
                        "coupled: peridynamics in Coupling/PD zone, finite "
                        "elements elsewhere, blended across an overlap.");
      prm.leave_subsection();
      PD::PeridynamicRegion::declare_parameters(prm);
      FEM::FiniteElementRegion::declare_parameters(prm);
      Coupling::OverlapCoupling::declare_parameters(prm);
    }



    Simulation::Simulation(dealii::ParameterHandler &prm,
                           dealii::TimerOutput      &timer,
                           const MPI_Comm            comm)
      : comm(comm)
      , timer(timer)
    {
      prm.enter_subsection("Simulation");
      model_name = prm.get("Model");
      prm.leave_subsection();
      std::vector<TimeIntegration::Link *> links;
      if (model_name == "fem")
        {
          fe = std::make_unique<FEM::FiniteElementRegion>(prm, timer, comm);
          regions.push_back(fe.get());
        }
      else if (model_name == "pd")
        {
          pd = std::make_unique<PD::PeridynamicRegion>(prm, timer, comm);
          regions.push_back(pd.get());
        }
      else
        {
          // The finite elements first: the slaved nodes live where their
          // cells do, and the integrator updates the source first.
          overlap =
            std::make_unique<Coupling::OverlapCoupling>(prm, timer, comm);
          fe = std::make_unique<FEM::FiniteElementRegion>(
            prm, timer, comm, &overlap->fe_subdomain());
          pd = std::make_unique<PD::PeridynamicRegion>(
            prm, timer, comm, &overlap->pd_subdomain(*fe));
          overlap->connect(*pd, *fe);
          regions = {fe.get(), pd.get()};
          links   = {overlap.get()};
          check_boundary_conditions(prm);
        }
      integrator =
        std::make_unique<TimeIntegration::Integrator>(regions, comm, links);

      // Probes in input order, from the region that has each.
      std::vector<unsigned int> next(regions.size(), 0);
      const unsigned int        n_probes = overlap ?
                                             overlap->probe_in_pd().size() :
                                             regions[0]->probe_samples().size();
      for (unsigned int p = 0; p < n_probes; ++p)
        {
          const unsigned int r = overlap && overlap->probe_in_pd()[p] ? 1 : 0;
          probe_source.emplace_back(r, next[r]++);
        }
    }



    void
    Simulation::check_boundary_conditions(dealii::ParameterHandler &prm) const
    {
      // Each condition must act on some unknown of one of the regions.
      const auto &fe_bcs = fe->prescribed_motion();
      const auto &pd_bcs = pd->prescribed_motion();
      for (unsigned int c = 0; c < fe_bcs.size(); ++c)
        {
          const unsigned long n =
            dealii::Utilities::MPI::sum(static_cast<unsigned long>(
                                          fe_bcs[c].index.size() +
                                          pd_bcs[c].index.size()),
                                        comm);
          if (n == 0)
            {
              Geometry::BoundaryConditionParameters boundary;
              boundary.parse_parameters(prm, 1.);
              const auto &bc = boundary.conditions[c];
              throw InputError(bc.name + "/Region",
                               "'" + bc.region.description() +
                                 "' contains no node of the body");
            }
        }
    }



    std::string
    Simulation::size_summary() const
    {
      std::string summary;
      for (const auto *region : regions)
        summary += region->size_summary();
      if (overlap)
        summary += overlap->size_summary();
      return summary;
    }



    unsigned long
    Simulation::n_nodes()
    {
      unsigned long n = 0;
      for (auto *region : regions)
        n += region->state().n_nodes;
      return dealii::Utilities::MPI::sum(n, comm);
    }



    std::vector<std::string>
    Simulation::warnings() const
    {
      std::vector<std::string> all;
      for (const auto *region : regions)
        for (const std::string &w : region->warnings())
          if (std::find(all.begin(), all.end(), w) == all.end())
            all.push_back(w);
      return all;
    }



    void
    Simulation::open_output(const IO::OutputParameters &output)
    {
      std::vector<std::string> names;
      for (const auto *region : regions)
        names.push_back(region->name());
      if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        {
          probes.open(output.directory);
          statistics.open(output.directory, names, overlap != nullptr);
        }
      field_writers.clear();
      if (output.write_vtu || output.write_hdf5)
        for (const auto *region : regions)
          field_writers.push_back(
            std::make_unique<IO::FieldWriter>(output.directory,
                                              region->name() + "_fields",
                                              output.write_vtu,
                                              output.write_hdf5,
                                              comm));
      output_open = true;
    }



    IO::StatisticsRow
    Simulation::statistics_row(const unsigned int step,
                               const double       time,
                               const double       dt,
                               const double       wall_time)
    {
      IO::StatisticsRow row;
      row.step      = step;
      row.time      = time;
      row.time_step = dt;
      row.wall_time = wall_time;
      for (auto *region : regions)
        {
          IO::RegionEnergies energies;
          energies.kinetic_energy = integrator->kinetic_energy(*region, dt);
          energies.strain_energy  = region->strain_energy();
          row.kinetic_energy += energies.kinetic_energy;
          row.strain_energy += energies.strain_energy;
          row.external_work += integrator->external_work(*region);
          row.max_velocity =
            std::max(row.max_velocity,
                     dealii::Utilities::MPI::max(
                       TimeIntegration::max_finite_speed(region->state()),
                       comm));
          const TimeIntegration::DamageStatistics damage =
            region->damage_statistics();
          row.broken_bonds += damage.broken_bonds;
          row.damaged_nodes += damage.damaged_nodes;
          row.fragments += damage.fragments;
          row.overlap_critical_bonds += damage.overlap_critical_bonds;
          row.regions.push_back(energies);
        }
      return row;
    }



    void
    Simulation::write_output(const unsigned int step,
                             const double       time,
                             const double       dt,
                             const double       wall_time,
                             const bool         fields)
    {
      if (!output_open)
        return;
      dealii::TimerOutput::Scope scope(timer, "output");
      std::vector<std::vector<TimeIntegration::ProbeSample>> by_region;
      for (const auto *region : regions)
        by_region.push_back(region->probe_samples());
      std::vector<TimeIntegration::ProbeSample> samples;
      for (const auto &[r, k] : probe_source)
        samples.push_back(by_region[r][k]);
      const IO::StatisticsRow row = statistics_row(step, time, dt, wall_time);
      last_row                    = row;
      if (fields)
        for (unsigned int r = 0; r < field_writers.size(); ++r)
          field_writers[r]->write(regions[r]->field_frame(), time);
      if (dealii::Utilities::MPI::this_mpi_process(comm) != 0)
        return;
      for (unsigned int p = 0; p < samples.size(); ++p)
        probes.write(time, p, samples[p]);
      statistics.write(row);
      probes.flush();
      statistics.flush();
    }
  } // namespace App
} // namespace perideal
