#ifndef perideal_time_integration_stability_h
#define perideal_time_integration_stability_h

#include <perideal/time_integration/region.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <string>
#include <vector>

namespace perideal
{
  namespace TimeIntegration
  {
    /**
     * The speed above which a run counts as unstable: no solid under impact
     * moves at ten times its dilatational wave speed, and an unstable
     * explicit step gets there within a few dozen steps.
     */
    inline double
    runaway_speed(const double wave_speed)
    {
      return 10. * wave_speed;
    }

    /** Whether @p speed is non-finite or beyond runaway_speed(). */
    inline bool
    is_runaway(const double speed, const double wave_speed)
    {
      return !std::isfinite(speed) || speed > runaway_speed(wave_speed);
    }

    /** Result of the stability check after a step. */
    struct StabilityReport
    {
      bool        stable = true;
      std::string message; ///< where and what, if not stable
      /** Largest node speed of all regions [m/s]. */
      double max_speed = 0;
    };

    /**
     * The one stability check: the largest node speed of every region
     * (one reduction per region and step); if one is runaway, the fastest
     * node of all processes is named with its position and speed.
     * Collective over @p comm.
     */
    StabilityReport
    check_stability(const std::vector<Region *> &regions, const MPI_Comm comm);

    /** "pd node 12 at (x, y, z), 734 m/s": the fastest node of all regions
     * and processes, ties to the first region and the lower rank
     * (collective over @p comm; the same string on every process). */
    std::string
    describe_fastest_node(const std::vector<Region *> &regions,
                          const MPI_Comm               comm);
  } // namespace TimeIntegration
} // namespace perideal

#endif
