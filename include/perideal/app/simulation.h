#ifndef perideal_app_simulation_h
#define perideal_app_simulation_h

#include <perideal/coupling/overlap_coupling.h>
#include <perideal/fem/fe_region.h>
#include <perideal/io/checkpoint_store.h>
#include <perideal/io/damage_milestones.h>
#include <perideal/io/field_writer.h>
#include <perideal/io/output_parameters.h>
#include <perideal/io/result_tables.h>
#include <perideal/pd/pd_region.h>
#include <perideal/time_integration/integrator.h>
#include <perideal/time_integration/time_loop.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <memory>
#include <string>
#include <vector>

namespace perideal
{
  namespace App
  {
    /**
     * One scene put together: the regions that "Simulation/Model" asks for,
     * the integrator that advances them, and the writers of probes.csv,
     * statistics.csv and the field series, which the time loop calls at
     * its output steps.
     */
    class Simulation : public TimeIntegration::Observer
    {
    public:
      /** Declare "Simulation/Model". */
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /** Read the model and build its regions (all input checks). */
      Simulation(dealii::ParameterHandler &prm,
                 dealii::TimerOutput      &timer,
                 const MPI_Comm            comm = MPI_COMM_WORLD);

      /** "pd", "fem" or "coupled". */
      const std::string &
      model() const
      {
        return model_name;
      }

      /** The regions' lines for the header. */
      std::string
      size_summary() const;

      /** The set-up warnings of all regions, each once, and of a
       * coupling whose PD zone has no node that is not slaved
       * (collective). */
      std::vector<std::string>
      warnings() const;

      /** Open the tables and field series in @p output's directory (which
       * must exist); checkpoints go to its folder checkpoints/, the newest
       * @p checkpoints_to_keep kept. With @p restart, the record of the
       * checkpoint to resume from (checked against this run's parameters
       * by check_restart()), the tables and series continue after it. */
      void
      open_output(const IO::OutputParameters &output,
                  const unsigned int          checkpoints_to_keep = 2,
                  const IO::CheckpointRecord *restart             = nullptr);

      /** The newest good checkpoint in @p directory for this run: found on
       * rank 0 (each refused one reported), its parameters compared with
       * this run's (an InputError naming the first that differs). */
      IO::CheckpointRecord
      find_restart(const std::string          &directory,
                   dealii::ConditionalOStream &pcout) const;

      void
      write_checkpoint(const TimeIntegration::LoopState &state) override;
      bool
      restore_checkpoint(TimeIntegration::LoopState &state) override;

      void
      write_output(const unsigned int step,
                   const double       time,
                   const double       dt,
                   const double       wall_time,
                   const bool         fields) override;

      /** The statistics row of the current step (collective). */
      IO::StatisticsRow
      statistics_row(const unsigned int step,
                     const double       time,
                     const double       dt,
                     const double       wall_time);

      /** PD nodes plus FE support points of all processes (collective). */
      unsigned long
      n_nodes();

      /** The statistics row of the latest output step. */
      const IO::StatisticsRow &
      last_statistics() const
      {
        return last_row;
      }

      /** The first broken bond and the separation, to the output
       * interval. */
      const IO::DamageMilestones &
      damage_milestones() const
      {
        return milestones;
      }

      TimeIntegration::Integrator &
      get_integrator()
      {
        return *integrator;
      }

      /** The peridynamic region, or nullptr. */
      PD::PeridynamicRegion *
      pd_region()
      {
        return pd.get();
      }

      /** The finite element region, or nullptr. */
      FEM::FiniteElementRegion *
      fe_region()
      {
        return fe.get();
      }
      /** The coupling of the two, or nullptr. */
      Coupling::OverlapCoupling *
      coupling()
      {
        return overlap.get();
      }

    private:
      /** Refuse entries that the chosen model would ignore: failure
       * criteria of the finite elements alone, tractions of the
       * peridynamics alone. */
      void
      refuse_entries_of_other_models(dealii::ParameterHandler &prm) const;

      /** Coupled: every boundary condition acts on one region at least. */
      void
      check_boundary_conditions(dealii::ParameterHandler &prm) const;

      MPI_Comm             comm;
      dealii::TimerOutput &timer;
      std::string          model_name;
      /** Before the regions: they hold its weight function. */
      std::unique_ptr<Coupling::OverlapCoupling> overlap;
      std::unique_ptr<PD::PeridynamicRegion>     pd;
      std::unique_ptr<FEM::FiniteElementRegion>  fe;
      std::vector<TimeIntegration::Region *>     regions;
      /** Per probe point: the region (index in regions) that samples it
       * and its index there. */
      std::vector<std::pair<unsigned int, unsigned int>> probe_source;
      std::unique_ptr<TimeIntegration::Integrator>       integrator;

      bool                                          output_open = false;
      IO::ProbeTable                                probes;
      IO::StatisticsTable                           statistics;
      std::vector<std::unique_ptr<IO::FieldWriter>> field_writers;
      /** Per region, its latest field frame (the storage of the next). */
      std::vector<TimeIntegration::FieldFrame> field_frames;
      IO::StatisticsRow                        last_row;
      IO::DamageMilestones                     milestones;
      /** Every parameter of this run (ShortPRM), for the checkpoints. */
      std::string  parameters_text;
      std::string  checkpoint_root;
      unsigned int checkpoints_to_keep = 2;
      /** The checkpoint this run resumes from (folder empty: none). */
      IO::CheckpointRecord restart;
    };
  } // namespace App
} // namespace perideal

#endif
