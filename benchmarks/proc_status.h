// Fields of /proc/self/status for the benchmarks' memory figures.
#ifndef perideal_benchmarks_proc_status_h
#define perideal_benchmarks_proc_status_h

#include <fstream>
#include <string>

namespace benchmarks
{
  /** A field of /proc/self/status in bytes ("VmHWM:", "RssFile:"); 0 if
   * the field is missing. */
  inline double
  status_bytes(const std::string &field)
  {
    std::ifstream in("/proc/self/status");
    std::string   line;
    while (std::getline(in, line))
      if (line.rfind(field, 0) == 0)
        return std::stod(line.substr(field.size())) * 1024.;
    return 0;
  }
} // namespace benchmarks

#endif
