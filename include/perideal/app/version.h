#ifndef perideal_app_version_h
#define perideal_app_version_h

#include <string>

namespace perideal
{
  namespace App
  {
    /** PeriDeal's version, the project's VERSION in CMakeLists.txt. */
    const char *
    version();

    /**
     * The commit of the source tree the executable was built from, taken
     * at each build (not at configure time): seven hex digits, with
     * "-dirty" when tracked files differed from the commit, or "unknown"
     * outside a git checkout. App::main() takes it from the executable;
     * a program that calls run_scene() itself (a test) gets
     * "unknown".
     */
    const std::string &
    git_revision();
  } // namespace App
} // namespace perideal

#endif
