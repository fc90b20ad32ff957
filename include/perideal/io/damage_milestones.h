#ifndef perideal_io_damage_milestones_h
#define perideal_io_damage_milestones_h

#include <perideal/io/result_tables.h>

#include <deal.II/base/mpi.h>

#include <cstdint>
#include <string>

namespace perideal
{
  namespace IO
  {
    /**
     * The two times a fracture study reads off a run (scripts/study.py
     * does the same from statistics.csv): the first output step with a
     * broken bond, and the separation, the first output step with more
     * fragments than at the start. Both are known to the output interval.
     * Every process sees the same rows, so every process holds the same
     * times.
     */
    class DamageMilestones
    {
    public:
      /** Take the statistics row of an output step, in time order. */
      void
      observe(const StatisticsRow &row);

      /**
       * A restart: take the rows of @p directory's statistics.csv within
       * its first @p bytes (the rows the checkpoint keeps), read on rank
       * 0 of @p comm and given to all (collective). Throws naming the file
       * if it lacks the columns time, broken_bonds or fragments.
       */
      void
      replay(const std::string  &directory,
             const std::uint64_t bytes,
             const MPI_Comm      comm);

      /** Time of the first output step with a broken bond, or a negative
       * value if none had one. */
      double
      first_broken_bond() const
      {
        return first_break;
      }

      /** Time of the first output step with more fragments than the
       * first, or a negative value if none had more. */
      double
      separation() const
      {
        return separation_time;
      }

      /** The log's line on the damage at the end (@p last, the last
       * row), or "" if no bond broke. */
      std::string
      summary(const StatisticsRow &last) const;

    private:
      void
      observe(double time, unsigned long broken_bonds, unsigned long fragments);

      bool          started           = false;
      unsigned long initial_fragments = 0;
      double        first_break       = -1;
      double        separation_time   = -1;
    };
  } // namespace IO
} // namespace perideal

#endif
