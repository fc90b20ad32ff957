#ifndef perideal_app_application_h
#define perideal_app_application_h

#include <perideal/io/result_tables.h>
#include <perideal/time_integration/time_loop.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace perideal
{
  namespace App
  {
    /** Declare every parameter of every model (what --print-parameters
     * shows). */
    void
    declare_all_parameters(dealii::ParameterHandler &prm);

    /**
     * Read @p filename into @p prm. Errors (unknown parameter, malformed
     * value, missing file) become an InputError that names the file and,
     * where deal.II reports it, the line.
     */
    void
    read_parameter_file(dealii::ParameterHandler &prm,
                        const std::string        &filename);

    /**
     * Run the scene described by @p prm (already read from @p filename):
     * create the output directory, copy the input into it, build the
     * simulation, run the time loop (from a checkpoint if @p options
     * say so). Returns the process exit code: 0 on success, 2 if the run
     * became unstable and was stopped, 3 if it stopped after writing a
     * checkpoint before its end time.
     */
    /** What the command line adds to a run. */
    struct RunOptions
    {
      /** Resume from the newest good checkpoint in this directory (a
       * run's output directory or a checkpoint folder); empty: start at
       * t = 0. */
      std::string restart;
      /** Stop with exit code 3 after writing this many checkpoints; 0: no
       * limit. */
      unsigned int stop_after_checkpoints = 0;
    };

    int
    run_scene(dealii::ParameterHandler &prm,
              const std::string        &filename,
              const RunOptions         &options = {});

    /** What a run gives beyond its files (for a parameter study). */
    struct RunResult
    {
      /** 0 done, 2 stopped as unstable, 3 stopped after a checkpoint (a
       * signal or --stop-after). */
      int                         exit_code = 0;
      TimeIntegration::RunSummary summary;
      /** Wall time of the whole run, set-up included [s]. */
      double wall_time = 0;
      /** PD nodes plus FE support points of all processes. */
      unsigned long n_nodes = 0;
      /** statistics.csv's last row. */
      IO::StatisticsRow last_statistics;
    };

    /** run_scene() with what the run gave. */
    RunResult
    run_scene_with_result(dealii::ParameterHandler &prm,
                          const std::string        &filename,
                          const RunOptions         &options = {});

    /** The executable: command line, error reporting, exit codes. */
    int
    main(int argc, char **argv);
  } // namespace App
} // namespace perideal

#endif
