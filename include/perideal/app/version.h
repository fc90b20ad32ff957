#ifndef perideal_app_version_h
#define perideal_app_version_h

namespace perideal
{
  namespace App
  {
    /** PeriDeal's version, the project's VERSION in CMakeLists.txt. */
    const char *
    version();

    /**
     * The commit of the source tree this binary was built from, taken at
     * build time (not at configure time): seven hex digits, with "-dirty"
     * when tracked files differed from the commit, or "unknown" outside a
     * git checkout.
     */
    const char *
    git_revision();
  } // namespace App
} // namespace perideal

#endif
