#include <perideal/io/damage_milestones.h>

#include <deal.II/base/utilities.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace perideal
{
  namespace IO
  {
    void
    DamageMilestones::observe(const StatisticsRow &row)
    {
      observe(row.time, row.broken_bonds, row.fragments);
    }



    void
    DamageMilestones::observe(const double        time,
                              const unsigned long broken_bonds,
                              const unsigned long fragments)
    {
      if (!started)
        {
          started           = true;
          initial_fragments = fragments;
        }
      if (first_break < 0 && broken_bonds > 0)
        first_break = time;
      if (separation_time < 0 && fragments > initial_fragments)
        separation_time = time;
    }



    void
    DamageMilestones::replay(const std::string  &directory,
                             const std::uint64_t bytes,
                             const MPI_Comm      comm)
    {
      const std::string filename = directory + "/statistics.csv";
      std::string       error;
      // Rank 0 reads the kept rows and gives the times it finds to all.
      if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        {
          std::ifstream     in(filename, std::ios::binary);
          std::string       text(bytes, '\0');
          std::stringstream kept;
          if (in.read(text.data(), bytes))
            kept.str(text);
          std::string line;
          int         column[3] = {-1, -1, -1};
          if (std::getline(kept, line))
            {
              const std::vector<std::string> names =
                dealii::Utilities::split_string_list(line, ',');
              const char *wanted[3] = {"time", "broken_bonds", "fragments"};
              for (unsigned int k = 0; k < 3; ++k)
                for (unsigned int c = 0; c < names.size(); ++c)
                  if (names[c] == wanted[k])
                    column[k] = c;
            }
          if (column[0] < 0 || column[1] < 0 || column[2] < 0)
            error = "cannot resume '" + filename +
                    "': it lacks the columns time, broken_bonds and "
                    "fragments in its first line";
          while (error.empty() && std::getline(kept, line))
            {
              const std::vector<std::string> fields =
                dealii::Utilities::split_string_list(line, ',');
              double value[3];
              for (unsigned int k = 0; k < 3 && error.empty(); ++k)
                if (static_cast<std::size_t>(column[k]) < fields.size())
                  value[k] = std::strtod(fields[column[k]].c_str(), nullptr);
                else
                  error = "cannot resume '" + filename +
                          "': a row has fewer columns than its header";
              if (error.empty())
                observe(value[0],
                        static_cast<unsigned long>(value[1]),
                        static_cast<unsigned long>(value[2]));
            }
        }
      error = dealii::Utilities::MPI::broadcast(comm, error, 0);
      if (!error.empty())
        throw std::runtime_error(error);
      double state[4] = {started ? 1. : 0.,
                         static_cast<double>(initial_fragments),
                         first_break,
                         separation_time};
      const int ierr = MPI_Bcast(state, 4, MPI_DOUBLE, 0, comm);
      AssertThrowMPI(ierr);
      started           = state[0] != 0;
      initial_fragments = static_cast<unsigned long>(state[1]);
      first_break       = state[2];
      separation_time   = state[3];
    }



    std::string
    DamageMilestones::summary(const StatisticsRow &last) const
    {
      if (last.broken_bonds == 0)
        return "";
      std::ostringstream out;
      out << "  damage                 " << last.broken_bonds
          << " broken bonds, " << last.damaged_nodes << " damaged nodes, "
          << last.fragments
          << (last.fragments == 1 ? " fragment" : " fragments")
          << " at t = " << last.time << " s\n"
          << "  first broken bond      by t = " << first_break << " s\n"
          << "  separation             ";
      if (separation_time >= 0)
        out << "by t = " << separation_time << " s (more than "
            << initial_fragments
            << (initial_fragments == 1 ? " fragment" : " fragments") << ")\n";
      else
        out << "none (" << initial_fragments
            << (initial_fragments == 1 ? " fragment" : " fragments")
            << " as at the start)\n";
      return out.str();
    }
  } // namespace IO
} // namespace perideal
