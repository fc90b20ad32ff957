#include <perideal/time_integration/central_difference.h>
#include <perideal/time_integration/stability.h>

#include <boost/serialization/utility.hpp> // all_gather of a pair

#include <algorithm>
#include <limits>
#include <sstream>

namespace perideal
{
  namespace TimeIntegration
  {
    namespace
    {
      /** Where the fastest node of all processes is, ties to the lower
       * rank (collective). */
      std::string
      locate(const Region &region, const FastestNode &fastest, MPI_Comm comm)
      {
        const auto all = dealii::Utilities::MPI::all_gather(
          comm, std::make_pair(fastest.speed, fastest.node));
        const unsigned int rank =
          dealii::Utilities::MPI::this_mpi_process(comm);
        unsigned int owner = 0;
        for (unsigned int r = 1; r < all.size(); ++r)
          if (all[r].first > all[owner].first)
            owner = r;
        return dealii::Utilities::MPI::broadcast(
          comm,
          rank == owner ? region.describe_node(fastest.node) : std::string(),
          owner);
      }
    } // namespace



    StabilityReport
    check_stability(const std::vector<Region *> &regions, const MPI_Comm comm)
    {
      StabilityReport report;
      for (Region *region : regions)
        {
          const StateView   state   = region->state();
          const FastestNode fastest = fastest_node(state);
          // Infinity survives the reduction where a NaN might not.
          const double speed = dealii::Utilities::MPI::max(fastest.speed, comm);
          report.max_speed   = std::max(report.max_speed, speed);
          const double c     = region->wave_speed();
          if (!report.stable || !is_runaway(speed, c))
            continue;

          const std::string  where = locate(*region, fastest, comm);
          std::ostringstream msg;
          msg << "the speed of " << region->name() << " " << where << " is ";
          if (std::isfinite(speed))
            msg << speed << " m/s, above ten times the wave speed ("
                << runaway_speed(c) << " m/s)";
          else
            msg << "not finite (limit " << runaway_speed(c) << " m/s)";
          report.stable  = false;
          report.message = msg.str();
        }
      return report;
    }



    std::string
    describe_fastest_node(const std::vector<Region *> &regions,
                          const MPI_Comm               comm)
    {
      Region     *fastest_region = nullptr;
      FastestNode fastest;
      double      fastest_speed = -1;
      for (Region *region : regions)
        {
          const FastestNode here = fastest_node(region->state());
          const double speed = dealii::Utilities::MPI::max(here.speed, comm);
          if (speed > fastest_speed ||
              (!std::isfinite(speed) && std::isfinite(fastest_speed)))
            {
              fastest_speed  = std::isfinite(speed) ?
                                 speed :
                                 std::numeric_limits<double>::infinity();
              fastest_region = region;
              fastest        = here;
            }
        }
      if (fastest_region == nullptr)
        return "no node";
      std::ostringstream out;
      out << fastest_region->name() << " "
          << locate(*fastest_region, fastest, comm) << ", " << fastest_speed
          << " m/s";
      return out.str();
    }
  } // namespace TimeIntegration
} // namespace perideal
