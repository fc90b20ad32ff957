#include <perideal/app/application.h>
#include <perideal/app/parameter_study.h>
#include <perideal/base/input_error.h>
#include <perideal/io/csv_file.h>
#include <perideal/io/earlier_results.h>
#include <perideal/time_integration/stop_request.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <regex>
#include <sstream>

namespace perideal
{
  namespace App
  {
    namespace
    {
      /** Whether @p value holds a variant {a|b} or an array {{a|b}}
       * (read_parameter_file() refuses braces that do not close). */
      bool
      has_variant(const std::string &value)
      {
        const std::optional<VariantBraces> b = variant_braces(value);
        return b && b->closed && b->n_values > 1;
      }

      /**
       * Call @p visit(entry, name, value) for every `set` line of @p text
       * whose value holds a variant {a|b} or an array {{a|b}}, with the
       * entry's path "A/B/Name"; what it returns replaces the line after
       * its indentation (std::nullopt keeps the line). Returns the text
       * with the replacements.
       */
      template <typename Visit>
      std::string
      visit_variant_lines(const std::string &text, const Visit &visit)
      {
        // String searches, not std::regex: its matcher recurses per
        // character and overflows the stack on a line of some 25 kB (a
        // list of a thousand probe points).
        std::vector<std::string> path;
        std::istringstream       in(text);
        std::ostringstream       out;
        std::string              line;
        while (std::getline(in, line))
          {
            const std::string s =
              dealii::Utilities::trim(line.substr(0, line.find('#')));
            std::optional<std::string> replacement;
            if (s.compare(0, 11, "subsection ") == 0)
              path.push_back(dealii::Utilities::trim(s.substr(11)));
            else if (s == "end" && !path.empty())
              path.pop_back();
            else if (s.compare(0, 4, "set ") == 0 &&
                     s.find('=') != std::string::npos)
              {
                const std::size_t equal = s.find('=');
                const std::string name =
                  dealii::Utilities::trim(s.substr(4, equal - 4));
                const std::string value =
                  dealii::Utilities::trim(s.substr(equal + 1));
                if (has_variant(value))
                  {
                    std::string entry;
                    for (const std::string &p : path)
                      entry += p + "/";
                    replacement = visit(entry + name, name, value);
                  }
              }
            if (replacement)
              // Indented as the line it replaces.
              out << line.substr(0, line.find_first_not_of(" \t"))
                  << *replacement << "\n";
            else
              out << line << "\n";
          }
        return out.str();
      }
    } // namespace



    std::optional<VariantBraces>
    variant_braces(const std::string &value)
    {
      const std::size_t open = value.find('{');
      if (open == std::string::npos)
        return std::nullopt;
      VariantBraces b;
      b.array                 = value.compare(open, 2, "{{") == 0;
      const std::size_t close = value.find(b.array ? "}}" : "}", open);
      b.closed                = close != std::string::npos;
      b.n_values              = std::count(value.begin() + open,
                              b.closed ? value.begin() + close : value.end(),
                              '|') +
                   1;
      return b;
    }



    std::vector<std::string>
    find_variant_entries(const std::string &filename)
    {
      {
        std::ifstream in(filename);
        if (!in)
          throw std::runtime_error("cannot open the parameter file '" +
                                   filename + "'");
      }
      std::vector<std::string> found;
      visit_variant_lines(read_parameter_text(filename),
                          [&](const std::string &entry,
                              const std::string &,
                              const std::string &) {
                            found.push_back(entry);
                            return std::optional<std::string>();
                          });
      return found;
    }



    namespace
    {
      /** @p text with the value of each variant entry of @p varied set to
       * the run's one of @p values (the variant kept in a comment). */
      std::string
      with_study_values(const std::string              &text,
                        const std::vector<std::string> &varied,
                        const std::vector<std::string> &values)
      {
        return visit_variant_lines(
          text,
          [&](const std::string &entry,
              const std::string &name,
              const std::string &variant) -> std::optional<std::string> {
            const auto k = std::find(varied.begin(), varied.end(), entry);
            if (k == varied.end())
              return std::nullopt;
            return "set " + name + " = " + values[k - varied.begin()] +
                   "  # this run's value of the study's " +
                   dealii::Utilities::trim(variant);
          });
      }
    } // namespace



    namespace
    {
      /** The value of the entry at @p path ("A/B/Entry"). */
      std::string
      get_entry(dealii::ParameterHandler &prm, const std::string &path)
      {
        const auto parts = dealii::Utilities::split_string_list(path, '/');
        for (unsigned int k = 0; k + 1 < parts.size(); ++k)
          prm.enter_subsection(parts[k]);
        const std::string value = prm.get(parts.back());
        for (unsigned int k = 0; k + 1 < parts.size(); ++k)
          prm.leave_subsection();
        return value;
      }

      /** A CSV field: quoted if it holds a comma or a quote. */
      std::string
      csv_field(const std::string &s)
      {
        if (s.find_first_of(",\"\n") == std::string::npos)
          return s;
        std::string q = "\"";
        for (const char c : s)
          q += (c == '"') ? std::string("\"\"") : std::string(1, c);
        return q + "\"";
      }

      std::string
      number(const double x)
      {
        std::ostringstream out;
        out << std::setprecision(10) << x;
        return out.str();
      }

      /** A milestone's time, or an empty field if it never came. */
      std::string
      optional_time(const double t)
      {
        return t < 0 ? std::string() : number(t);
      }

      /** Thrown by a run that a stop signal ended: the study ends. */
      struct StudyStopped
      {
        unsigned int run;
      };

      /** Remove the run_NNN directories and study.csv of an earlier study
       * in @p base (rank 0): the directory then holds this study alone,
       * except for files the runs did not write, which stay in their
       * run_NNN (IO::remove_run_directory()). Says so on @p out. */
      void
      remove_earlier_study(const std::string &base, std::ostream &out)
      {
        namespace fs = std::filesystem;
        static const std::regex  run_directory("run_[0-9]{3,}");
        unsigned int             n_removed = 0;
        std::vector<std::string> kept;
        std::error_code          ec;
        for (const fs::directory_entry &entry :
             fs::directory_iterator(base, ec))
          if (entry.is_directory(ec) &&
              std::regex_match(entry.path().filename().string(), run_directory))
            {
              if (IO::remove_run_directory(entry.path().string()))
                ++n_removed;
              else
                kept.push_back(entry.path().filename().string());
            }
        fs::remove(fs::path(base) / "study.csv", ec);
        if (n_removed > 0)
          out << "study: removed " << n_removed
              << (n_removed == 1 ? " run directory" : " run directories")
              << " of an earlier study in " << base << "\n";
        if (!kept.empty())
          {
            std::sort(kept.begin(), kept.end());
            out << "study: kept files of other names in";
            for (const std::string &k : kept)
              out << " " << k;
            out << " (their results of an earlier study removed)\n";
          }
      }

      /** Runs one combination per call of MultipleParameterLoop::loop(). */
      class StudyRunner : public dealii::MultipleParameterLoop::UserClass
      {
      public:
        StudyRunner(const std::string              &filename,
                    const std::vector<std::string> &varied)
          : filename(filename)
          , varied(varied)
          , root(dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
        {
          header = "run,directory";
          for (const std::string &v : varied)
            header += "," + csv_field(v);
          header +=
            ",status,exit_code,wall_time,n_nodes,n_steps,node_steps,end_time,"
            "time_step,final_time_step,step_changes,largest_energy_growth,"
            "broken_bonds,damaged_nodes,fragments,first_broken_bond_time,"
            "separation_time,max_velocity,"
            "kinetic_energy,strain_energy,external_work,total_energy,message";
        }

        void
        create_new(const unsigned int run) override
        {
          run_no = run;
        }

        void
        run(dealii::ParameterHandler &prm) override
        {
          std::ostringstream name;
          name << "run_" << std::setw(3) << std::setfill('0') << run_no;
          // A run refused while a subsection was entered (an error in
          // Geometry, say) leaves prm there: back to the top level, the one
          // that holds Output.
          while (!prm.subsection_path_exists({"Output"}))
            prm.leave_subsection();
          // The study's directory is that of the file; each run's is set
          // here (and stays set in prm until the next run resets it).
          prm.enter_subsection("Output");
          if (base.empty())
            {
              base = prm.get("Directory");
              if (root)
                remove_earlier_study(base, std::cout);
            }
          const std::string directory = base + "/" + name.str();
          prm.set("Directory", directory);
          prm.leave_subsection();

          std::vector<std::string> values;
          for (const std::string &v : varied)
            values.push_back(get_entry(prm, v));
          if (root)
            {
              std::cout << "\nstudy run " << run_no << ":";
              for (unsigned int k = 0; k < varied.size(); ++k)
                std::cout << (k ? "," : "") << " " << varied[k] << " = "
                          << values[k];
              std::cout << " -> " << directory << "\n" << std::endl;
            }

          RunResult   result;
          std::string status = "done", message;
          try
            {
              RunOptions options;
              // The run's values and its own directory (a later set
              // wins): the copy is the input of this run.
              options.input_text =
                with_study_values(expanded_parameter_text(filename),
                                  varied,
                                  values) +
                "\n# The directory of this run of the study:\nsubsection "
                "Output\n  set Directory = " +
                directory + "\nend\n";
              options.message_prefix =
                "study run " + std::to_string(run_no) + ": ";
              result = run_scene_with_result(prm, filename, options);
              if (result.exit_code == 2)
                {
                  status  = "unstable";
                  message = result.summary.message;
                }
              else if (result.exit_code == 3)
                {
                  status  = "stopped";
                  message = result.summary.stopped ?
                              "stopped by a stop signal, after a checkpoint" :
                              "stopped by a stop signal during the set-up";
                }
            }
          catch (const InputError &e)
            {
              result.exit_code = 1;
              status           = "error";
              message          = e.what();
            }
          catch (const std::exception &e)
            {
              result.exit_code = 1;
              status           = "error";
              message          = e.what();
            }
          if (status == "error" && root)
            std::cerr << "perideal: study run " << run_no
                      << ": error: " << message << std::endl;
          worst_exit_code = std::max(worst_exit_code, result.exit_code);

          std::ostringstream row;
          row << run_no << "," << csv_field(name.str());
          for (const std::string &v : values)
            row << "," << csv_field(v);
          const auto                        &r = result.last_statistics;
          const TimeIntegration::RunSummary &s = result.summary;
          row << "," << status << "," << result.exit_code << ","
              << number(result.wall_time) << "," << result.n_nodes << ","
              << s.n_steps << ","
              << static_cast<double>(result.n_nodes) * s.n_steps << ","
              << number(s.time) << "," << number(s.time_step) << ","
              << number(s.n_step_changes > 0 ? s.final_time_step : s.time_step)
              << "," << s.n_step_changes << ","
              << number(s.largest_energy_growth) << "," << r.broken_bonds << ","
              << r.damaged_nodes << "," << r.fragments << ","
              << optional_time(result.milestones.first_broken_bond()) << ","
              << optional_time(result.milestones.separation()) << ","
              << number(r.max_velocity) << "," << number(r.kinetic_energy)
              << "," << number(r.strain_energy) << ","
              << number(r.external_work) << ","
              << number(r.kinetic_energy + r.strain_energy - r.external_work)
              << "," << csv_field(message);
          rows.push_back(row.str());
          if (root)
            write_table();
          if (status == "stopped")
            throw StudyStopped{run_no};
        }

        int worst_exit_code = 0;

      private:
        /** study.csv anew after every run, through a temporary name: the
         * table on disk is always whole. */
        void
        write_table() const
        {
          std::filesystem::create_directories(base);
          std::string table = header + "\n";
          for (const std::string &row : rows)
            table += row + "\n";
          IO::write_file_atomically(base + "/study.csv", table);
        }

        std::string              filename;
        std::vector<std::string> varied;
        bool                     root;
        unsigned int             run_no = 0;
        std::string              base;
        std::string              header;
        std::vector<std::string> rows;
      };
    } // namespace



    int
    run_parameter_study(const std::string              &filename,
                        const std::vector<std::string> &varied)
    {
      dealii::MultipleParameterLoop prm;
      declare_all_parameters(prm);
      read_parameter_file(prm, filename);
      StudyRunner runner(filename, varied);
      // SIGTERM and SIGINT end the running combination at a checkpoint,
      // as in a single run, and then the study.
      TimeIntegration::StopRequest::install();
      try
        {
          prm.loop(runner);
        }
      catch (const StudyStopped &stopped)
        {
          if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
            std::cout << "study stopped: run " << stopped.run
                      << " was stopped by a stop signal; study.csv holds "
                         "the runs up to it"
                      << std::endl;
          return 3;
        }
      return runner.worst_exit_code;
    }
  } // namespace App
} // namespace perideal
