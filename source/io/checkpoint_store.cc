#include <perideal/base/binary_archive.h>
#include <perideal/io/checkpoint_store.h>
#include <perideal/io/csv_file.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <stdexcept>

namespace perideal
{
  namespace IO
  {
    namespace fs = std::filesystem;

    namespace
    {
      const char *record_header = "PeriDeal checkpoint record 1";

      /** The step of a folder named step_NNNNNNNN, or -1. */
      long
      folder_step(const fs::path &folder)
      {
        const std::string name = folder.filename().string();
        if (name.size() != 13 || name.rfind("step_", 0) != 0 ||
            !std::all_of(name.begin() + 5, name.end(), [](char c) {
              return c >= '0' && c <= '9';
            }))
          return -1;
        return std::stol(name.substr(5));
      }

      /** The checkpoint folders under @p root, newest first. */
      std::vector<fs::path>
      checkpoint_folders(const fs::path &root)
      {
        std::vector<std::pair<long, fs::path>> found;
        std::error_code                        error;
        for (const auto &entry : fs::directory_iterator(root, error))
          if (entry.is_directory() && folder_step(entry.path()) >= 0)
            found.emplace_back(folder_step(entry.path()), entry.path());
        std::sort(found.begin(), found.end(), [](const auto &a, const auto &b) {
          return a.first > b.first;
        });
        std::vector<fs::path> folders;
        for (const auto &f : found)
          folders.push_back(f.second);
        return folders;
      }

      /** Path/entry to value, in the order of a ShortPRM text. */
      std::vector<std::pair<std::string, std::string>>
      flatten_prm(const std::string &text)
      {
        std::vector<std::pair<std::string, std::string>> entries;
        std::vector<std::string>                         sections;
        std::istringstream                               in(text);
        std::string                                      line;
        auto trim = [](std::string s) {
          const auto b = s.find_first_not_of(" \t\r");
          const auto e = s.find_last_not_of(" \t\r");
          return b == std::string::npos ? std::string() :
                                          s.substr(b, e - b + 1);
        };
        while (std::getline(in, line))
          {
            line = trim(line);
            if (line.rfind("subsection ", 0) == 0)
              sections.push_back(trim(line.substr(11)));
            else if (line == "end")
              {
                if (!sections.empty())
                  sections.pop_back();
              }
            else if (line.rfind("set ", 0) == 0)
              {
                const auto  eq   = line.find('=');
                std::string path = trim(line.substr(4, eq - 4));
                for (auto s = sections.rbegin(); s != sections.rend(); ++s)
                  path = *s + "/" + path;
                entries.emplace_back(path,
                                     eq == std::string::npos ?
                                       std::string() :
                                       trim(line.substr(eq + 1)));
              }
          }
        return entries;
      }
    } // namespace



    const CheckpointFile &
    CheckpointRecord::file(const std::string &name) const
    {
      for (const CheckpointFile &f : files)
        if (f.name == name)
          return f;
      throw Base::ArchiveError("the checkpoint in '" + folder +
                               "' has no file '" + name + "'");
    }



    std::string
    checkpoint_folder(const std::string &root, const unsigned int step)
    {
      std::ostringstream name;
      name << root << "/step_" << std::setw(8) << std::setfill('0') << step;
      return name.str();
    }



    void
    write_checkpoint_record(const CheckpointRecord &record)
    {
      std::ostringstream out;
      out << record_header << "\n"
          << "step " << record.step << "\n"
          << "time " << std::setprecision(17) << record.time << "\n"
          << "processes " << record.n_processes << "\n"
          << "files " << record.files.size() << "\n";
      for (const CheckpointFile &f : record.files)
        out << f.name << " " << f.size << " " << f.hash << "\n";
      // With their length: a record cut short is not taken for whole.
      out << "parameters " << record.parameters.size() << "\n"
          << record.parameters;
      write_file_atomically(record.folder + "/record", out.str());
    }



    CheckpointRecord
    read_checkpoint_record(const std::string &folder)
    {
      CheckpointRecord record;
      record.folder = folder;
      std::ifstream in(folder + "/record");
      if (!in)
        throw Base::ArchiveError("'" + folder +
                                 "' has no record: the checkpoint was not "
                                 "completed");
      std::string line, word;
      std::getline(in, line);
      if (line != record_header)
        throw Base::ArchiveError(
          "'" + folder + "/record' is not a PeriDeal checkpoint record");
      std::size_t n_files = 0;
      in >> word >> record.step >> word >> record.time >> word >>
        record.n_processes >> word >> n_files;
      for (std::size_t k = 0; k < n_files && in; ++k)
        {
          CheckpointFile f;
          in >> f.name >> f.size >> f.hash;
          record.files.push_back(f);
        }
      std::getline(in, line);
      std::getline(in, line);
      if (in && line == "parameters")
        throw Base::ArchiveError("'" + folder +
                                 "/record' was written by an earlier version "
                                 "of PeriDeal, whose checkpoints this one "
                                 "does not read");
      std::istringstream parameters_line(line);
      std::size_t        n_bytes = 0;
      parameters_line >> word >> n_bytes;
      if (!in || word != "parameters" || !parameters_line ||
          record.n_processes == 0)
        throw Base::ArchiveError("'" + folder + "/record' is damaged");
      std::ostringstream rest;
      rest << in.rdbuf();
      record.parameters = rest.str();
      if (record.parameters.size() != n_bytes)
        throw Base::ArchiveError(
          "'" + folder + "/record' is truncated or altered: " +
          std::to_string(record.parameters.size()) +
          " bytes of parameters instead of " + std::to_string(n_bytes));
      for (const CheckpointFile &f : record.files)
        Base::ArchiveReader(folder + "/" + f.name, f.size, f.hash);
      return record;
    }



    CheckpointRecord
    find_newest_checkpoint(const std::string        &directory,
                           std::vector<std::string> &refused)
    {
      const fs::path dir(directory);
      if (!fs::is_directory(dir))
        throw std::runtime_error("--restart: '" + directory +
                                 "' is not a directory");
      std::vector<fs::path> candidates;
      if (fs::exists(dir / "record") || folder_step(dir) >= 0)
        candidates.push_back(dir);
      else
        candidates = checkpoint_folders(
          fs::is_directory(dir / "checkpoints") ? dir / "checkpoints" : dir);
      for (const fs::path &folder : candidates)
        try
          {
            return read_checkpoint_record(folder.string());
          }
        catch (const Base::ArchiveError &e)
          {
            refused.push_back(e.what());
          }
      throw std::runtime_error(
        "--restart: no complete checkpoint in '" + directory + "'" +
        (refused.empty() ? std::string() : " (" + refused.back() + ")"));
    }



    void
    prune_checkpoints(const std::string &root, const unsigned int keep)
    {
      unsigned int n_complete = 0;
      for (const fs::path &folder : checkpoint_folders(root))
        {
          const bool complete = fs::exists(folder / "record");
          // An incomplete one newer than every complete one may be being
          // written; the older ones are left-overs of a crash.
          if ((complete && ++n_complete > keep) ||
              (!complete && n_complete > 0))
            {
              std::error_code error;
              fs::remove_all(folder, error);
            }
        }
    }



    ParameterDifference
    first_physics_difference(const std::string &checkpoint_prm,
                             const std::string &current_prm)
    {
      const auto old_entries = flatten_prm(checkpoint_prm);
      std::map<std::string, std::string> now;
      for (const auto &[path, value] : flatten_prm(current_prm))
        now[path] = value;
      for (const auto &[path, value] : old_entries)
        {
          if (path.rfind("Output/", 0) == 0 || path == "Simulation/End time")
            continue;
          const auto        it = now.find(path);
          const std::string here =
            it == now.end() ? "(undeclared)" : it->second;
          if (here != value)
            return {path, here, value};
        }
      return {};
    }
  } // namespace IO
} // namespace perideal
