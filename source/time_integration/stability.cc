#include <perideal/time_integration/central_difference.h>
#include <perideal/time_integration/stability.h>

#include <algorithm>
#include <limits>
#include <sstream>

namespace perideal
{
  namespace TimeIntegration
  {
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

          // The fastest node of all processes, ties to the lower rank.
          const auto all = dealii::Utilities::MPI::all_gather(
            comm, std::make_pair(fastest.speed, fastest.node));
          const unsigned int rank =
            dealii::Utilities::MPI::this_mpi_process(comm);
          unsigned int owner = 0;
          for (unsigned int r = 1; r < all.size(); ++r)
            if (all[r].first > all[owner].first)
              owner = r;
          const std::string where = dealii::Utilities::MPI::broadcast(
            comm,
            rank == owner ? region->describe_node(fastest.node) : std::string(),
            owner);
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
  } // namespace TimeIntegration
} // namespace perideal
