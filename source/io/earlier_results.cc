#include <perideal/io/earlier_results.h>

#include <filesystem>
#include <regex>
#include <system_error>

namespace perideal
{
  namespace IO
  {
    unsigned int
    remove_matching(const std::string &directory,
                    const std::regex  &name,
                    const bool         directories)
    {
      namespace fs      = std::filesystem;
      unsigned int    n = 0;
      std::error_code ec;
      for (const fs::directory_entry &entry :
           fs::directory_iterator(directory, ec))
        if ((directories ? entry.is_directory(ec) :
                           entry.is_regular_file(ec)) &&
            std::regex_match(entry.path().filename().string(), name))
          n += fs::remove_all(entry.path(), ec) > 0;
      return n;
    }



    unsigned int
    remove_earlier_results(const std::string &directory)
    {
      // A frame's pieces, files and records (FieldWriter's names).
      static const std::regex field_file(
        "[a-z]+_fields(-[0-9]+(\\.[0-9]+)?\\.(vtu|pvtu|h5)|\\.pvd|\\.xdmf)"
        "(\\.tmp)?");
      static const std::regex checkpoint("step_[0-9]+(\\.tmp)?");
      return remove_matching(directory, field_file, false) +
             remove_matching(directory + "/checkpoints", checkpoint, true);
    }



    bool
    remove_run_directory(const std::string &directory)
    {
      namespace fs = std::filesystem;
      // The files every run writes (Simulation::open_output(), the copies
      // of the input in application.cc).
      static const std::regex run_file(
        "(probes\\.csv|statistics\\.csv|parameters\\.prm|"
        "input\\.(prm|json|xml))(\\.tmp)?");
      remove_earlier_results(directory);
      remove_matching(directory, run_file, false);
      std::error_code ec;
      // remove() takes empty directories only.
      fs::remove(fs::path(directory) / "checkpoints", ec);
      fs::remove(directory, ec);
      return !fs::exists(directory, ec);
    }
  } // namespace IO
} // namespace perideal
