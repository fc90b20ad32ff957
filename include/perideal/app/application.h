#ifndef perideal_app_application_h
#define perideal_app_application_h

#include <perideal/io/damage_milestones.h>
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
     * The text of the parameter file @p filename with DOS (CRLF) and old
     * Mac (CR) line ends made LF: a file saved on Windows reads as the same
     * file (deal.II would keep a CR before a continuation backslash's line
     * end, and see a CR-only file as one line). A file holding control
     * bytes is refused with the line of the first: it is not a parameter
     * file, and deal.II's message would stop at its first NUL.
     */
    std::string
    read_parameter_text(const std::string &filename);

    /**
     * The text of the parameter file @p filename with each include line
     * replaced by the text of the file it names (recursively, between a
     * comment line holding the include line and one naming the file's
     * end): the input.prm of a run then holds the whole input and runs
     * again from any directory. deal.II reads an included file as if its
     * text stood in place of the line (the file must close the
     * subsections it opens), so the expansion reads the same. For a file
     * whose includes read_parameter_file() has accepted (it refuses
     * cycles and missing files).
     */
    std::string
    expanded_parameter_text(const std::string &filename);

    /**
     * Read @p filename into @p prm. Errors (unknown parameter, malformed
     * value, missing file) become an InputError that names the file and,
     * where deal.II reports it, the line. An include line's relative path
     * is taken from the including file's directory if the file is there,
     * else from the working directory (deal.II's rule); the includes are
     * expanded before deal.II reads the text, and every message names the
     * file and line where the fault stands.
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
      /** The text kept as input.prm; empty: the parameter file with its
       * includes expanded (expanded_parameter_text()). A parameter study
       * gives the file with each variant replaced by the run's value. */
      std::string input_text;
      /** Put before the run's messages on the error stream ("study run
       * 2: "); empty for a single run. */
      std::string message_prefix;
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
      /** The first broken bond and the separation. */
      IO::DamageMilestones milestones;
    };

    /** run_scene() with what the run gave. */
    RunResult
    run_scene_with_result(dealii::ParameterHandler &prm,
                          const std::string        &filename,
                          const RunOptions         &options = {});

    /** The executable: command line, error reporting, exit codes;
     * @p git_revision is the executable's (git_revision()). */
    int
    main(int argc, char **argv, const char *git_revision = "unknown");
  } // namespace App
} // namespace perideal

#endif
