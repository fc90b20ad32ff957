#ifndef perideal_io_earlier_results_h
#define perideal_io_earlier_results_h

#include <regex>
#include <string>

namespace perideal
{
  namespace IO
  {
    /**
     * Remove from the output directory @p directory what an earlier run
     * wrote there and a new run from the start would not overwrite: the
     * field files of every series (`<region>_fields-NNNNN...`, their
     * `.pvd` and `.xdmf` records, the `.tmp` names they pass through) and
     * the checkpoints (`checkpoints/step_*`). The tables and the copy of
     * the input are written anew. Only these names are touched, so a
     * directory shared with other files keeps them. Returns the number
     * of files and checkpoint folders removed.
     */
    unsigned int
    remove_earlier_results(const std::string &directory);

    /**
     * Remove a run's output directory @p directory as a run wrote it: its
     * earlier results (remove_earlier_results()), its tables and the
     * copies of its input, then the `checkpoints` folder and @p directory
     * itself if nothing else is left in them. Returns whether
     * @p directory is gone; a directory that holds other files (a user's
     * notes) stays with them.
     */
    bool
    remove_run_directory(const std::string &directory);

    /** Remove the entries of @p directory whose name matches @p name:
     * regular files, or (@p directories) folders with their contents.
     * Returns how many were removed; a missing directory holds none. */
    unsigned int
    remove_matching(const std::string &directory,
                    const std::regex  &name,
                    const bool         directories);
  } // namespace IO
} // namespace perideal

#endif
