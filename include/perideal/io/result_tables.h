#ifndef perideal_io_result_tables_h
#define perideal_io_result_tables_h

#include <perideal/io/csv_file.h>
#include <perideal/time_integration/region.h>

#include <string>
#include <vector>

namespace perideal
{
  namespace IO
  {
    /** probes.csv: one row per probe and output time. */
    class ProbeTable
    {
    public:
      /** Create probes.csv in @p directory, or continue it after its
       * first @p continue_at bytes (restart). */
      void
      open(const std::string &directory, const std::uint64_t continue_at = 0);
      /** Bytes in the file after the latest flush(). */
      std::uint64_t
      size() const
      {
        return file.size();
      }
      void
      write(const double                        time,
            const unsigned int                  probe,
            const TimeIntegration::ProbeSample &s);
      /** Write the rows so far to the file (at every output step). */
      void
      flush()
      {
        file.flush();
      }

    private:
      CsvFile file;
    };

    /** The energies of one region at an output step. */
    struct RegionEnergies
    {
      double kinetic_energy = 0;
      double strain_energy  = 0;
    };

    /** One row of statistics.csv. */
    struct StatisticsRow
    {
      unsigned int  step           = 0;
      double        time           = 0;
      double        time_step      = 0;
      double        kinetic_energy = 0;
      double        strain_energy  = 0;
      double        external_work  = 0;
      double        max_velocity   = 0;
      unsigned long broken_bonds   = 0;
      unsigned long damaged_nodes  = 0;
      unsigned long fragments      = 0;
      double        wall_time      = 0;
      /** Bonds of the overlap at their criterion (they do not break). */
      unsigned long overlap_critical_bonds = 0;
      /** Per region (in the order given to open()), when there are
       * several. */
      std::vector<RegionEnergies> regions;
    };

    /**
     * statistics.csv: one row per output step, the totals of all regions,
     * and with more than one region their energies in columns
     * NAME_kinetic_energy, NAME_strain_energy; a coupled scene adds
     * overlap_critical_bonds.
     */
    class StatisticsTable
    {
    public:
      /** Create statistics.csv in @p directory, or continue it after
       * its first @p continue_at bytes (restart). */
      void
      open(const std::string              &directory,
           const std::vector<std::string> &region_names   = {},
           const bool                      overlap_column = false,
           const std::uint64_t             continue_at    = 0);
      /** Bytes in the file after the latest flush(). */
      std::uint64_t
      size() const
      {
        return file.size();
      }
      void
      write(const StatisticsRow &row);
      /** Write the rows so far to the file (at every output step). */
      void
      flush()
      {
        file.flush();
      }

    private:
      CsvFile      file;
      unsigned int n_region_columns = 0;
      bool         overlap_column   = false;
    };
  } // namespace IO
} // namespace perideal

#endif
