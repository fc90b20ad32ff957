#ifndef perideal_app_parameter_study_h
#define perideal_app_parameter_study_h

#include <optional>
#include <string>
#include <vector>

namespace perideal
{
  namespace App
  {
    /** The braces of a parameter value in deal.II's MultipleParameterLoop
     * syntax, from its first '{': a variant {a|b} or an array {{a|b}}. */
    struct VariantBraces
    {
      bool array = false;
      /** Whether the '}' (an array's '}}') follows. */
      bool closed = false;
      /** The values between the braces (or to the end if not closed). */
      std::size_t n_values = 0;
    };

    /** The braces of @p value, or std::nullopt if it has no '{'. The one
     * reading of the syntax for the checks and the study. */
    std::optional<VariantBraces>
    variant_braces(const std::string &value);

    /**
     * The entries of the parameter file @p filename whose value is a
     * variant list of deal.II's MultipleParameterLoop, `set Horizon factor
     * = {2.015 | 3.015}`, as paths "Peridynamics/Horizon factor" in the
     * order of the file, and the array entries `{{a | b}}`, which do not
     * make runs of their own but give the n-th run their n-th value (to
     * vary entries together with the file's one variant). Included files
     * are not searched: read_parameter_file() refuses a variant there.
     */
    std::vector<std::string>
    find_variant_entries(const std::string &filename);

    /**
     * A parameter study: every combination of the variant entries of
     * @p filename (@p varied, from find_variant_entries()) is run through
     * run_scene_with_result() into its own subdirectory run_001, run_002,
     * ... of Output/Directory, and study.csv there gets one row per run as
     * soon as it ends: the run, its directory, the varied values, status
     * and exit code, wall time, nodes, steps, node-steps, the time steps,
     * the energy check's largest growth and the last statistics row. A run
     * that fails or becomes unstable is recorded and the study goes on.
     * Returns the largest exit code of the runs (0 done, 1 input error,
     * 2 unstable). Collective over MPI_COMM_WORLD.
     */
    int
    run_parameter_study(const std::string              &filename,
                        const std::vector<std::string> &varied);
  } // namespace App
} // namespace perideal

#endif
