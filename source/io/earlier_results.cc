#include <perideal/io/earlier_results.h>

#include <filesystem>
#include <regex>
#include <system_error>

namespace perideal
{
  namespace IO
  {
    unsigned int
    remove_earlier_results(const std::string &directory)
    {
      namespace fs = std::filesystem;
      // A frame's pieces, files and records (FieldWriter's names).
      static const std::regex field_file(
        "[a-z]+_fields(-[0-9]+(\\.[0-9]+)?\\.(vtu|pvtu|h5)|\\.pvd|\\.xdmf)"
        "(\\.tmp)?");
      static const std::regex checkpoint("step_[0-9]+(\\.tmp)?");
      unsigned int            n = 0;
      std::error_code         ec;
      for (const fs::directory_entry &entry :
           fs::directory_iterator(directory, ec))
        if (entry.is_regular_file(ec) &&
            std::regex_match(entry.path().filename().string(), field_file))
          n += fs::remove(entry.path(), ec);
      const fs::path checkpoints = fs::path(directory) / "checkpoints";
      if (fs::is_directory(checkpoints, ec))
        for (const fs::directory_entry &entry :
             fs::directory_iterator(checkpoints, ec))
          if (entry.is_directory(ec) &&
              std::regex_match(entry.path().filename().string(), checkpoint))
            n += fs::remove_all(entry.path(), ec) > 0;
      return n;
    }
  } // namespace IO
} // namespace perideal
