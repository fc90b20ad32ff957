#include <perideal/app/simulation.h>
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
                        dealii::Patterns::Selection("pd|fem"),
                        "pd: the whole body is peridynamic (correspondence "
                        "model); fem: the whole body is finite elements.");
      prm.leave_subsection();
      PD::PeridynamicRegion::declare_parameters(prm);
      FEM::FiniteElementRegion::declare_parameters(prm);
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
      if (model_name == "fem")
        {
          fe = std::make_unique<FEM::FiniteElementRegion>(prm, timer, comm);
          regions.push_back(fe.get());
        }
      else
        {
          pd = std::make_unique<PD::PeridynamicRegion>(prm, timer, comm);
          regions.push_back(pd.get());
        }
      integrator = std::make_unique<TimeIntegration::Integrator>(regions, comm);
    }



    std::string
    Simulation::size_summary() const
    {
      std::string summary;
      for (const auto *region : regions)
        summary += region->size_summary();
      return summary;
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
          statistics.open(output.directory, names);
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
      dealii::TimerOutput::Scope                scope(timer, "output");
      std::vector<TimeIntegration::ProbeSample> samples;
      for (const auto *region : regions)
        {
          const auto s = region->probe_samples();
          samples.insert(samples.end(), s.begin(), s.end());
        }
      const IO::StatisticsRow row = statistics_row(step, time, dt, wall_time);
      if (fields)
        for (unsigned int r = 0; r < field_writers.size(); ++r)
          field_writers[r]->write(regions[r]->field_frame(), time);
      if (dealii::Utilities::MPI::this_mpi_process(comm) != 0)
        return;
      for (unsigned int p = 0; p < samples.size(); ++p)
        probes.write(time, p, samples[p]);
      statistics.write(row);
    }
  } // namespace App
} // namespace perideal
