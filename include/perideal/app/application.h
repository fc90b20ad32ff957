#ifndef perideal_app_application_h
#define perideal_app_application_h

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
     * simulation, run the time loop. Returns the process exit code: 0 on
     * success, 2 if the run became unstable and was stopped.
     */
    int
    run_scene(dealii::ParameterHandler &prm, const std::string &filename);

    /** The executable: command line, error reporting, exit codes. */
    int
    main(int argc, char **argv);
  } // namespace App
} // namespace perideal

#endif
