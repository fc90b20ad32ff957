#include <perideal/app/application.h>
#include <perideal/app/parameter_study.h>
#include <perideal/app/setup_checks.h>
#include <perideal/app/simulation.h>
#include <perideal/app/structured_input.h>
#include <perideal/app/version.h>
#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/geometry/boundary_conditions.h>
#include <perideal/geometry/probe_points.h>
#include <perideal/geometry/scene.h>
#include <perideal/io/csv_file.h>
#include <perideal/io/earlier_results.h>
#include <perideal/io/field_writer.h>
#include <perideal/io/output_parameters.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/time_integration/stop_request.h>
#include <perideal/time_integration/time_loop.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <system_error>

namespace perideal
{
  namespace App
  {
    namespace
    {
      const char *usage =
        "Usage: perideal [options] file.prm\n"
        "\n"
        "Runs the scene described by the parameter file file.prm (or\n"
        "file.json, file.xml in deal.II's formats). Variant\n"
        "entries (set Horizon factor = {2.015 | 3.015}) make a parameter\n"
        "study: every combination runs into Output/Directory/run_NNN and\n"
        "Output/Directory/study.csv gets a row per run.\n"
        "\n"
        "Options:\n"
        "  --help               print this text and exit\n"
        "  --print-parameters   print every parameter with its default and\n"
        "                       documentation in prm format and exit\n"
        "  --restart DIR        resume from the newest good checkpoint in DIR\n"
        "                       (the interrupted run's Output/Directory or one\n"
        "                       of its checkpoints/step_NNNNNNNN); file.prm\n"
        "                       may change only Output (not its Directory)\n"
        "                       and Simulation/End time\n"
        "  --stop-after N       stop after writing N checkpoints (exit code 3)\n"
        "\n"
        "Exit codes: 0 done, 1 bad input or output that cannot be written\n"
        "(a full disk), 2 unstable, 3 stopped after a checkpoint (SIGTERM,\n"
        "SIGINT or --stop-after; resume with --restart). A second signal\n"
        "ends the run at once, with the signal's own code (143, 130).\n"
        "\n"
        "Threads: every core, or DEAL_II_NUM_THREADS (at least 1) per process.\n";

    } // namespace



    void
    declare_all_parameters(dealii::ParameterHandler &prm)
    {
      Simulation::declare_parameters(prm);
      TimeIntegration::TimeLoopParameters::declare_parameters(prm);
      IO::OutputParameters::declare_parameters(prm);
      Geometry::Scene::declare_parameters(prm);
      Materials::MaterialParameters::declare_parameters(prm);
      Geometry::InitialConditionParameters::declare_parameters(prm);
      Geometry::BoundaryConditionParameters::declare_parameters(prm);
      Geometry::declare_probe_parameters(prm);
    }



    std::string
    read_parameter_text(const std::string &filename)
    {
      std::ifstream      in(filename, std::ios::binary);
      std::ostringstream raw;
      raw << in.rdbuf();
      std::string text = raw.str();
      // A UTF-8 byte-order mark (some Windows editors write one) is no
      // part of the first line.
      if (text.compare(0, 3, "\xEF\xBB\xBF") == 0)
        text.erase(0, 3);
      // A binary file would reach deal.II's reader, whose message stops
      // at the first NUL and prints the rest raw.
      unsigned int line = 1;
      for (const char c : text)
        {
          const auto byte = static_cast<unsigned char>(c);
          if (byte < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f' &&
              c != '\v')
            {
              std::ostringstream message;
              message << "the parameter file '" << filename
                      << "' is not a text file: line " << line
                      << " holds the control byte 0x" << std::hex
                      << std::setw(2) << std::setfill('0')
                      << static_cast<unsigned int>(byte)
                      << " (a parameter file has 'subsection', 'set', "
                         "'end' and 'include' lines)";
              throw std::runtime_error(message.str());
            }
          line += c == '\n';
        }
      std::string lf;
      lf.reserve(text.size());
      for (std::size_t i = 0; i < text.size(); ++i)
        if (text[i] != '\r')
          lf += text[i];
        else if (i + 1 == text.size() || text[i + 1] != '\n')
          lf += '\n';
      return lf;
    }



    namespace
    {
      /** A line without its comment and surrounding blanks, tabs read as
       * blanks (as deal.II reads them: 'include<TAB>file' is an include). */
      std::string
      statement(const std::string &line)
      {
        std::string s = line.substr(0, line.find('#'));
        std::replace(s.begin(), s.end(), '\t', ' ');
        return dealii::Utilities::trim(s);
      }

      /** Whether @p s (a statement()) is an include line; @p file gets
       * the name it gives (empty if none). */
      bool
      is_include(const std::string &s, std::string &file)
      {
        if (s.compare(0, 8, "include ") != 0 &&
            s.compare(0, 8, "INCLUDE ") != 0 && s != "include" &&
            s != "INCLUDE")
          return false;
        file = dealii::Utilities::trim(s.substr(7));
        return true;
      }

      /**
       * The file that the include line of @p including names as
       * @p included: a relative path is taken from @p including's
       * directory if a file is there (as a C preprocessor does), else from
       * the directory perideal runs in (deal.II's rule, kept so that older
       * inputs still read).
       */
      std::string
      resolve_include(const std::string &included, const std::string &including)
      {
        namespace fs = std::filesystem;
        const fs::path path(included),
          directory = fs::path(including).parent_path();
        std::error_code ec;
        if (path.is_absolute() || directory.empty())
          return included;
        // Not normalised: 'link/..' is the link's target's parent, which
        // only the file system knows.
        const fs::path beside = directory / path;
        return fs::is_regular_file(beside, ec) ? beside.string() : included;
      }

      /**
       * Check that every 'subsection' line of @p text (the file
       * @p filename) has its 'end' and every 'end' a subsection: deal.II
       * finds this too, but says only that the counts differ, not where.
       * An included file closes what it opens, so an include line leaves
       * the nesting as it is.
       */
      void
      check_subsections(const std::string &text, const std::string &filename)
      {
        std::istringstream                                in(text);
        std::string                                       line;
        std::vector<std::pair<unsigned int, std::string>> open;
        for (unsigned int n = 1; std::getline(in, line); ++n)
          {
            std::string s = statement(line);
            // A continued line ends with a backslash.
            const unsigned int first = n;
            while (!s.empty() && s.back() == '\\' && std::getline(in, line))
              {
                s = s.substr(0, s.size() - 1) + ' ' + statement(line);
                ++n;
              }
            if (std::string file; is_include(s, file))
              continue;
            if (s.compare(0, 11, "subsection ") == 0 ||
                s.compare(0, 11, "SUBSECTION ") == 0)
              open.emplace_back(first, dealii::Utilities::trim(s.substr(11)));
            else if (s == "end" || s == "END")
              {
                if (open.empty())
                  throw std::runtime_error(
                    "line " + std::to_string(first) + " of '" + filename +
                    "': 'end' without a subsection to end");
                open.pop_back();
              }
          }
        if (!open.empty())
          throw std::runtime_error(
            "line " + std::to_string(open.back().first) + " of '" + filename +
            "': 'subsection " + open.back().second + "' has no matching 'end'");
      }

      /**
       * A value with a brace is either a parameter study's variant
       * {a|b|...} or a slip, and deal.II checks neither against the
       * entry's pattern (a study's values only as each run starts, without
       * naming the entry). Check each value the entry @p name in
       * subsection @p path would take against its pattern now, through
       * @p prm (parse_input() sets the file's values again afterwards);
       * @p where names the line.
       */
      void
      check_braced_value(dealii::ParameterHandler       &prm,
                         const std::vector<std::string> &path,
                         const std::string              &name,
                         const std::string              &value,
                         const std::string              &where)
      {
        const std::size_t open = value.find('{'), close = value.rfind('}');
        if (open == std::string::npos)
          return;
        // The values as deal.II's MultipleParameterLoop makes them.
        const bool balanced = close != std::string::npos && close > open;
        std::vector<std::string> values;
        if (!balanced)
          values.push_back(value);
        else
          {
            std::string inner = value.substr(open + 1, close - open - 1);
            if (!inner.empty() && inner.front() == '{')
              inner.erase(0, 1);
            if (!inner.empty() && inner.back() == '}')
              inner.pop_back();
            // Every alternative, an empty one too (split_string_list()
            // drops a trailing empty one, deal.II's study does not).
            std::size_t from = 0;
            while (true)
              {
                const std::size_t bar = inner.find('|', from);
                values.push_back(
                  value.substr(0, open) +
                  dealii::Utilities::trim(inner.substr(from, bar - from)) +
                  value.substr(close + 1));
                if (bar == std::string::npos)
                  break;
                from = bar + 1;
              }
          }
        std::string entry;
        for (const std::string &p : path)
          entry += p + "/";
        entry += name;
        for (const std::string &v : values)
          {
            for (const std::string &p : path)
              prm.enter_subsection(p);
            std::string error;
            try
              {
                prm.set(name, v);
              }
            catch (const dealii::ExceptionBase &e)
              {
                error = Base::exception_text(e);
              }
            for (unsigned int k = 0; k < path.size(); ++k)
              prm.leave_subsection();
            if (error.empty())
              continue;
            // deal.II's text: "The string <v> does not match the given
            // pattern <P>."
            const std::size_t from = error.find("pattern <");
            const std::string allowed =
              from != std::string::npos && error.size() > from + 11 ?
                error.substr(from + 9, error.size() - from - 11) :
                error;
            throw std::runtime_error(
              where + "'" + entry + "' = '" + v +
              "' does not match its pattern " + allowed +
              (balanced && values.size() > 1 ?
                 std::string("; it is one of the values of '") + value + "'" :
                 std::string("; braces make a parameter study: "
                             "{a|b} with two or more values")));
          }
      }

      /**
       * Check that every 'subsection' and 'set' line of @p text names a
       * declared subsection or entry, and say where it is declared if it
       * is not: deal.II's message names neither the current subsection nor
       * the right one; check the values with braces (check_braced_value()).
       * @p text has its includes expanded (read_parameter_file()); the
       * places it names are those of the expanded text.
       */
      void
      check_declared(dealii::ParameterHandler &prm,
                     const std::string        &text,
                     const std::string        &filename)
      {
        // The declared paths, from the printed defaults.
        std::ostringstream printed;
        prm.print_parameters(printed, dealii::ParameterHandler::ShortPRM);
        std::set<std::string>                           subsections{""};
        std::map<std::string, std::vector<std::string>> entries;
        {
          std::istringstream       in(printed.str());
          std::string              line;
          std::vector<std::string> path;
          const auto               joined = [&path]() {
            std::string s;
            for (const std::string &p : path)
              s += (s.empty() ? "" : "/") + p;
            return s;
          };
          while (std::getline(in, line))
            {
              const std::string s = statement(line);
              if (s.compare(0, 11, "subsection ") == 0)
                {
                  path.push_back(dealii::Utilities::trim(s.substr(11)));
                  subsections.insert(joined());
                }
              else if (s == "end" && !path.empty())
                path.pop_back();
              else if (s.compare(0, 4, "set ") == 0)
                entries[dealii::Utilities::trim(s.substr(4, s.find('=') - 4))]
                  .push_back(joined());
            }
        }

        std::istringstream       in(text);
        std::string              line;
        std::vector<std::string> path;
        std::string              current;
        for (unsigned int n = 1; std::getline(in, line); ++n)
          {
            const std::string s = statement(line);
            if (std::string file;
                is_include(s, file) || (!s.empty() && s.back() == '\\'))
              return;
            const std::string where =
              "line " + std::to_string(n) + " of '" + filename + "': ";
            const std::string in_current = current.empty() ?
                                             std::string("at the top level") :
                                             "in subsection '" + current + "'";
            if (s.compare(0, 11, "subsection ") == 0 ||
                s.compare(0, 11, "SUBSECTION ") == 0)
              {
                const std::string name = dealii::Utilities::trim(s.substr(11));
                const std::string next =
                  current.empty() ? name : current + "/" + name;
                if (subsections.count(next) == 0)
                  {
                    std::string known;
                    for (const std::string &sub : subsections)
                      if (!sub.empty() && sub.size() > current.size() &&
                          sub.compare(0, current.size(), current) == 0 &&
                          (current.empty() || sub[current.size()] == '/') &&
                          sub.find('/', current.size() + 1) ==
                            std::string::npos)
                        known +=
                          (known.empty() ? "" : ", ") +
                          sub.substr(current.empty() ? 0 : current.size() + 1);
                    throw std::runtime_error(where + "no subsection '" + name +
                                             "' is declared " + in_current +
                                             (known.empty() ?
                                                std::string(" (it has none)") :
                                                " (it has: " + known + ")"));
                  }
                path.push_back(name);
                current = next;
              }
            else if ((s == "end" || s == "END") && !path.empty())
              {
                path.pop_back();
                current.clear();
                for (const std::string &p : path)
                  current += (current.empty() ? "" : "/") + p;
              }
            else if ((s.compare(0, 4, "set ") == 0 ||
                      s.compare(0, 4, "SET ") == 0) &&
                     s.find('=') != std::string::npos)
              {
                const std::string name =
                  dealii::Utilities::trim(s.substr(4, s.find('=') - 4));
                const auto found = entries.find(name);
                if (found != entries.end() &&
                    std::find(found->second.begin(),
                              found->second.end(),
                              current) != found->second.end())
                  {
                    check_braced_value(prm,
                                       path,
                                       name,
                                       dealii::Utilities::trim(
                                         s.substr(s.find('=') + 1)),
                                       where);
                    continue;
                  }
                std::string elsewhere;
                if (found != entries.end())
                  for (const std::string &p : found->second)
                    elsewhere += (elsewhere.empty() ? "" : ", ") + p;
                throw std::runtime_error(
                  where + "no entry '" + name + "' is declared " + in_current +
                  (elsewhere.empty() ?
                     std::string(" (perideal --print-parameters lists them)") :
                     "; '" + name + "' is an entry of " + elsewhere));
              }
          }
      }

      /**
       * Check the braces of every 'set' line of @p text (the file
       * @p filename): a variant is {a|b|...} with two or more values. An
       * array {{a|b|...}} gives the n-th run its n-th value (deal.II's
       * MultipleParameterLoop), to vary entries together: it needs one
       * variant in the file (with several, deal.II orders the runs by the
       * order of declaration, not of the file) and as many values as it.
       * Otherwise these reach the entry's conversion, whose message names
       * neither the file nor the line. In a file that another includes
       * (@p included) no value may have a brace: a study takes its
       * variants from the file it is given.
       */
      void
      check_variant_syntax(const std::string &text,
                           const std::string &filename,
                           const bool         included)
      {
        std::istringstream in(text);
        std::string        line;
        // The variants and arrays found, to match their lengths.
        struct Found
        {
          unsigned int line;
          std::string  value;
          std::size_t  n_values;
        };
        std::vector<Found> variants, arrays;
        for (unsigned int n = 1; std::getline(in, line); ++n)
          {
            const std::string s = statement(line);
            if (s.compare(0, 4, "set ") != 0 ||
                s.find('{') == std::string::npos)
              continue;
            const std::string where =
              "line " + std::to_string(n) + " of '" + filename + "': ";
            const std::string value =
              dealii::Utilities::trim(s.substr(s.find('=') + 1));
            if (included)
              throw std::runtime_error(
                where + "'" + value +
                "': a variant {a|b} or array {{a|b}} in an included file; a "
                "parameter study takes its variants from the file it is "
                "given");
            const std::optional<VariantBraces> braces = variant_braces(value);
            if (!braces)
              continue;
            const bool        array    = braces->array;
            const std::size_t n_values = braces->n_values;
            if (!braces->closed)
              {
                if (n_values > 1)
                  throw std::runtime_error(
                    where + "'" + value + "': " +
                    (array ? "an array {{a|b}} without its closing '}}'" :
                             "a variant {a|b} without its closing '}'"));
                continue;
              }
            if (n_values < 2)
              throw std::runtime_error(
                where + "'" + value + "': " +
                (array ? "an array needs two or more values, {{a|b}}" :
                         "a variant needs two or more values, {a|b}"));
            (array ? arrays : variants).push_back({n, value, n_values});
          }
        const std::string place = " of '" + filename + "': ";
        for (const Found &a : arrays)
          if (variants.size() != 1)
            throw std::runtime_error(
              "line " + std::to_string(a.line) + place + "'" + a.value +
              "': an array {{a|b}} gives the n-th run its n-th value and "
              "needs exactly one variant {a|b} in the file (it has " +
              std::to_string(variants.size()) +
              (variants.size() == 1 ? ")" :
                                      "; {a|b} alone runs every "
                                      "combination)"));
          else if (a.n_values != variants[0].n_values)
            throw std::runtime_error(
              "line " + std::to_string(a.line) + place + "'" + a.value +
              "': an array of " + std::to_string(a.n_values) +
              " values, but the variant '" + variants[0].value + "' (line " +
              std::to_string(variants[0].line) + " of '" + filename +
              "') has " + std::to_string(variants[0].n_values) +
              ": the n-th run takes the n-th value of each");
      }



      /**
       * Check the include lines of @p text (the file @p filename) and of
       * the files they include before they are read: each must open
       * (resolve_include()) and close the subsections it opens, and no
       * file may include itself, which would recurse without end.
       * @p chain holds the files being included, outermost first.
       */
      void
      check_includes(const std::string        &text,
                     const std::string        &filename,
                     std::vector<std::string> &chain)
      {
        std::istringstream in(text);
        std::string        line;
        for (unsigned int n = 1; std::getline(in, line); ++n)
          {
            std::string included;
            if (!is_include(statement(line), included))
              continue;
            const std::string where =
              "line " + std::to_string(n) + " of '" + filename + "': ";
            if (included.empty())
              throw std::runtime_error(where +
                                       "'include' names no file to include");
            const std::string named = included;
            included                = resolve_include(named, filename);
            {
              // Before this rule deal.II took the working directory's file:
              // an input that names two different files is refused, not
              // read differently without a word.
              namespace fs = std::filesystem;
              std::error_code ec;
              if (included != named && fs::is_regular_file(named, ec) &&
                  !fs::equivalent(included, named, ec))
                throw std::runtime_error(
                  where + "the included file '" + named + "' is both '" +
                  included + "' (beside '" + filename +
                  "', which an include takes first) and '" + named +
                  "' in the directory perideal runs in: give the path of "
                  "the one meant from '/', or remove the other");
            }
            std::ifstream file(included);
            if (!file || std::filesystem::is_directory(included))
              throw std::runtime_error(
                where + "cannot open the included file '" + named + "'" +
                (std::filesystem::path(named).is_absolute() ?
                   std::string() :
                   " (a relative path is taken from the directory of '" +
                     filename +
                     "', then from the directory perideal runs "
                     "in)"));
            std::error_code   ec;
            const std::string id =
              std::filesystem::weakly_canonical(included, ec).string();
            if (std::find(chain.begin(), chain.end(), id) != chain.end())
              throw std::runtime_error(where + "'" + included +
                                       "' includes itself (directly or "
                                       "through the files it includes)");
            chain.push_back(id);
            const std::string included_text = read_parameter_text(included);
            check_subsections(included_text, included);
            check_variant_syntax(included_text, included, true);
            check_includes(included_text, included, chain);
            chain.pop_back();
          }
      }



    } // namespace



    namespace
    {
      /** Where a line of an expanded parameter text comes from. */
      struct LineOrigin
      {
        std::string  file;
        unsigned int line;
      };

      /** The text of @p filename with its include lines expanded
       * (expanded_parameter_text()) onto @p out, and each line's file and
       * line onto @p origin. */
      void
      expand_into(const std::string       &filename,
                  std::ostringstream      &out,
                  std::vector<LineOrigin> &origin)
      {
        const std::string  text = read_parameter_text(filename);
        std::istringstream in(text);
        std::string        line;
        for (unsigned int n = 1; std::getline(in, line); ++n)
          {
            std::string included;
            if (!is_include(statement(line), included))
              {
                out << line << "\n";
                origin.push_back({filename, n});
                continue;
              }
            const std::string path = resolve_include(included, filename);
            out << "# " << line << "\n";
            origin.push_back({filename, n});
            expand_into(path, out, origin);
            out << "# end of '" << path << "'\n";
            origin.push_back({filename, n});
          }
      }

      /**
       * @p message with every place in the expanded text of @p filename
       * ("line N of 'F'" of the checks here, "Line <N> of file <F>" of
       * deal.II) turned into the file and line it comes from.
       */
      std::string
      relocated(const std::string             &message,
                const std::string             &filename,
                const std::vector<LineOrigin> &origin)
      {
        std::string result = message;
        for (const bool dealii_form : {false, true})
          {
            const std::string head = dealii_form ? "Line <" : "line ";
            const std::string tail = dealii_form ?
                                       "> of file <" + filename + ">" :
                                       " of '" + filename + "'";
            std::size_t       at   = 0;
            while ((at = result.find(head, at)) != std::string::npos)
              {
                const std::size_t digits = at + head.size();
                std::size_t       end    = digits;
                while (end < result.size() &&
                       std::isdigit(static_cast<unsigned char>(result[end])))
                  ++end;
                const unsigned long n =
                  end > digits && end - digits < 10 ?
                    std::stoul(result.substr(digits, end - digits)) :
                    0;
                if (n == 0 || n > origin.size() ||
                    result.compare(end, tail.size(), tail) != 0)
                  {
                    at = end;
                    continue;
                  }
                const LineOrigin &o = origin[n - 1];
                const std::string place =
                  dealii_form ?
                    "Line <" + std::to_string(o.line) + "> of file <" + o.file +
                      ">" :
                    "line " + std::to_string(o.line) + " of '" + o.file + "'";
                result.replace(at, end + tail.size() - at, place);
                at += place.size();
              }
          }
        return result;
      }
    } // namespace



    std::string
    expanded_parameter_text(const std::string &filename)
    {
      std::ostringstream      out;
      std::vector<LineOrigin> origin;
      expand_into(filename, out, origin);
      return out.str();
    }



    void
    read_parameter_file(dealii::ParameterHandler &prm,
                        const std::string        &filename)
    {
      {
        std::ifstream in(filename);
        if (!in || std::filesystem::is_directory(filename))
          throw std::runtime_error("cannot open the parameter file '" +
                                   filename + "'");
      }
      const std::string extension =
        std::filesystem::path(filename).extension().string();
      // deal.II's own readers for its XML and JSON formats.
      if (extension == ".xml" || extension == ".json")
        {
          read_structured_parameter_file(prm, filename);
          return;
        }

      const std::string text = read_parameter_text(filename);
      {
        // A file without a statement would run the defaults (a one-cell
        // box), which fail at a check that does not say why.
        std::istringstream in(text);
        std::string        line;
        bool               empty = true;
        while (empty && std::getline(in, line))
          empty = statement(line).empty();
        if (empty)
          throw std::runtime_error(
            "the parameter file '" + filename +
            "' is empty: it has no 'set', 'subsection' or 'include' line "
            "(perideal --print-parameters prints them all)");
      }
      check_subsections(text, filename);
      check_variant_syntax(text, filename, false);
      std::error_code          ec;
      std::vector<std::string> chain = {
        std::filesystem::weakly_canonical(filename, ec).string()};
      check_includes(text, filename, chain);
      // deal.II would take an included file's relative path from the
      // working directory: the includes are expanded here (resolve_include())
      // and deal.II reads one text, whose places the messages give back.
      std::ostringstream      expanded;
      std::vector<LineOrigin> origin;
      expand_into(filename, expanded, origin);
      try
        {
          check_declared(prm, expanded.str(), filename);
          std::istringstream in(expanded.str());
          prm.parse_input(in, filename);
        }
      catch (const dealii::ExceptionBase &e)
        {
          throw std::runtime_error(relocated("in the parameter file '" +
                                               filename +
                                               "': " + Base::exception_text(e),
                                             filename,
                                             origin));
        }
      catch (const std::runtime_error &e)
        {
          throw std::runtime_error(relocated(e.what(), filename, origin));
        }
    }



    namespace
    {
      /** The input of a run into its output directory: the text the
       * options give, or a parameter file with its includes expanded
       * (expanded_parameter_text()), as input.prm; an XML or JSON file
       * as it is, as input.xml or input.json.
       * Through a temporary name, as every output. */
      void
      write_input_copy(const std::string &filename,
                       const RunOptions  &options,
                       const std::string &directory)
      {
        const std::string extension =
          std::filesystem::path(filename).extension().string();
        // An XML or JSON input keeps its format and its extension.
        const bool other_format = options.input_text.empty() &&
                                  (extension == ".xml" || extension == ".json");
        const std::string copy =
          directory + "/input" + (other_format ? extension : ".prm");
        std::string text;
        if (!options.input_text.empty())
          text = options.input_text;
        else if (other_format)
          {
            std::ostringstream in;
            in << std::ifstream(filename, std::ios::binary).rdbuf();
            text = in.str();
          }
        else
          text = expanded_parameter_text(filename);
        // Checked at the close, the temporary file removed if it fails: a
        // restart into a full disk keeps the interrupted run's copy.
        IO::write_file_atomically(copy, text);
      }



      /** Header, simulation, output directory and time loop of run_scene(). */
      RunResult
      run_simulation(dealii::ParameterHandler                  &prm,
                     const std::string                         &filename,
                     const RunOptions                          &options,
                     const IO::OutputParameters                &output,
                     const TimeIntegration::TimeLoopParameters &loop,
                     dealii::TimerOutput                       &timer,
                     dealii::ConditionalOStream                &pcout)
      {
        dealii::Timer  wall;
        RunResult      result;
        const MPI_Comm comm = MPI_COMM_WORLD;
        pcout << "PeriDeal " << version() << " (git " << git_revision() << ")\n"
              << "  input                  " << filename << "\n"
              << "  MPI processes          "
              << dealii::Utilities::MPI::n_mpi_processes(comm) << "\n"
              << "  threads per process    "
              << dealii::MultithreadInfo::n_threads() << "\n"
              << "  model                  ";
        prm.enter_subsection("Simulation");
        // Flushed: the set-up of a large scene takes a while.
        pcout << prm.get("Model") << std::endl;
        prm.leave_subsection();

        check_output_directory(output.directory, comm);
        std::unique_ptr<Simulation> simulation;
        {
          dealii::TimerOutput::Scope scope(timer, "setup");
          simulation = std::make_unique<Simulation>(prm, timer, comm);
        }
        pcout << simulation->size_summary();
        for (const std::string &w : simulation->warnings())
          pcout << "  warning: " << w << "\n";
        // A stop signal during the set-up: nothing has been written yet,
        // and nothing is (the time loop would first run a step and write a
        // checkpoint).
        if (dealii::Utilities::MPI::max(
              TimeIntegration::StopRequest::pending() != 0 ? 1 : 0, comm) > 0)
          {
            pcout << "stopped: by a stop signal during the set-up, before "
                     "any output (nothing written)"
                  << std::endl;
            result.exit_code = 3;
            return result;
          }
        IO::CheckpointRecord restart;
        if (!options.restart.empty())
          {
            restart = simulation->find_restart(options.restart, pcout);
            pcout << "  restart from           " << restart.folder << "\n";
            // The tables are continued: without them there is nothing to
            // continue, and no directory is made for it.
            std::string missing;
            if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
              for (const char *table : {"probes.csv", "statistics.csv"})
                if (missing.empty() && !std::filesystem::is_regular_file(
                                         output.directory + "/" + table))
                  missing = table;
            missing = dealii::Utilities::MPI::broadcast(comm, missing, 0);
            if (!missing.empty())
              throw InputError("Output/Directory",
                               "'" + output.directory + "/" + missing +
                                 "' is missing: a restart continues the "
                                 "tables of the interrupted run; restart "
                                 "with the Output/Directory it wrote");
          }

        // Only a fully checked input gets an output directory. Rank 0
        // makes it; its verdict reaches every process, none is left
        // waiting for one that failed.
        std::string  directory_error;
        unsigned int n_removed = 0;
        if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
          try
            {
              std::filesystem::create_directories(output.directory);
              // A run from the start leaves one run's results there, not
              // the frames and checkpoints of a longer one before it.
              if (options.restart.empty())
                n_removed = IO::remove_earlier_results(output.directory);
              write_input_copy(filename, options, output.directory);
              // Every value the run took, and the code that took them.
              std::ostringstream all;
              all << "# PeriDeal " << version() << " (git " << git_revision()
                  << "): every parameter of this run\n";
              prm.print_parameters(all, dealii::ParameterHandler::ShortPRM);
              IO::write_file_atomically(output.directory + "/parameters.prm",
                                        all.str());
            }
          catch (const std::filesystem::filesystem_error &e)
            {
              directory_error = e.code().message();
            }
          catch (const std::exception &e)
            {
              directory_error = e.what();
            }
        directory_error =
          dealii::Utilities::MPI::broadcast(comm, directory_error, 0);
        if (!directory_error.empty())
          throw InputError("Output/Directory",
                           "cannot create '" + output.directory +
                             "' or write into it: " + directory_error);
        pcout << "  output directory       " << output.directory << "\n";
        if (n_removed > 0)
          pcout << "  earlier results        " << n_removed
                << " field files and checkpoints of an earlier run removed\n";
        simulation->open_output(output,
                                loop.checkpoints_to_keep,
                                options.restart.empty() ? nullptr : &restart);

        const TimeIntegration::RunSummary summary =
          TimeIntegration::run_time_loop(simulation->get_integrator(),
                                         loop,
                                         *simulation,
                                         pcout);
        result.summary         = summary;
        result.n_nodes         = simulation->n_nodes();
        result.last_statistics = simulation->last_statistics();
        result.milestones      = simulation->damage_milestones();
        result.wall_time       = wall.wall_time();
        if (!summary.stable)
          {
            // The message is the same on every process.
            if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
              std::cerr << "perideal: " << options.message_prefix
                        << summary.message << std::endl;
            result.exit_code = 2;
            return result;
          }
        if (summary.stopped)
          {
            // A study's run resumes from its own copy of the input, which
            // holds its values (the study file cannot be restarted).
            const bool study_run = !options.input_text.empty();
            pcout << "stopped: at step " << summary.n_steps
                  << ", t = " << summary.time << " s, after a checkpoint, by "
                  << summary.stop_reason << "; resume with perideal --restart "
                  << output.directory << " "
                  << (study_run ? output.directory + "/input.prm" : filename)
                  << (study_run ? " (this run of the study; the study's "
                                  "later runs were not started)" :
                                  "")
                  << std::endl;
            result.exit_code = 3;
            return result;
          }
        if (summary.n_step_changes > 0)
          pcout << "  time step: followed the stable estimate down "
                << summary.n_step_changes << " times, from "
                << summary.time_step << " s to " << summary.final_time_step
                << " s (the log shows each fall of 5% or more)\n";
        if (loop.energy_tolerance > 0)
          pcout << "  energy balance: largest growth "
                << summary.largest_energy_growth
                << " of the energy in play (Simulation/Energy tolerance "
                << loop.energy_tolerance << ")\n";
        pcout << result.milestones.summary(result.last_statistics);
        pcout << "done: " << summary.n_steps << " steps to t = " << summary.time
              << " s" << std::endl;
        return result;
      }
    } // namespace



    int
    run_scene(dealii::ParameterHandler &prm,
              const std::string        &filename,
              const RunOptions         &options)
    {
      return run_scene_with_result(prm, filename, options).exit_code;
    }



    RunResult
    run_scene_with_result(dealii::ParameterHandler &prm,
                          const std::string        &filename,
                          const RunOptions         &options)
    {
      const MPI_Comm             comm = MPI_COMM_WORLD;
      dealii::ConditionalOStream pcout(
        std::cout, dealii::Utilities::MPI::this_mpi_process(comm) == 0);

      IO::OutputParameters output;
      output.parse_parameters(prm);
      TimeIntegration::TimeLoopParameters loop;
      loop.parse_parameters(prm);
      loop.stop_after_checkpoints = options.stop_after_checkpoints;

      // Errors are carried out of the timer's scope: a TimerOutput
      // destroyed during stack unwinding would print a warning.
      std::exception_ptr error;
      RunResult          result;
      {
        dealii::TimerOutput timer(comm,
                                  pcout,
                                  output.print_timing_summary ?
                                    dealii::TimerOutput::summary :
                                    dealii::TimerOutput::never,
                                  dealii::TimerOutput::wall_times);
        try
          {
            result = run_simulation(
              prm, filename, options, output, loop, timer, pcout);
          }
        catch (...)
          {
            error = std::current_exception();
            timer.disable_output();
          }
      }
      if (error)
        std::rethrow_exception(error);
      return result;
    }



    namespace
    {
      /**
       * A run started without a launcher (no mpirun, srun or PMI rank in
       * the environment) is one process: Open MPI would still probe UCX
       * for a network, 0.2 s of its start; the ob1 layer over shared
       * memory needs no probe. It would also start its runtime daemon
       * (orted) for the singleton, another 0.14 s: an isolated singleton
       * has none. Isolated singletons share one job id, so two of them
       * must not meet in MPI-IO's shared files: one process writes its
       * HDF5 files through the POSIX driver (IO::FieldWriter) and makes
       * no other MPI-IO call. Nor in the session directory named by that
       * id: each gets a tree of its own (Open MPI creates and removes
       * it), or one run's exit could remove the directory another run is
       * creating. Settings of the user's own (OMPI_MCA_*) are kept.
       */
      void
      configure_single_process_start()
      {
        for (const char *launched : {"OMPI_COMM_WORLD_SIZE",
                                     "PMIX_RANK",
                                     "PMI_RANK",
                                     "PMI_SIZE",
                                     "SLURM_STEP_ID"})
          if (std::getenv(launched) != nullptr)
            return;
        setenv("OMPI_MCA_pml", "ob1", 0);
        setenv("OMPI_MCA_ess_singleton_isolated", "1", 0);
        std::error_code       error;
        std::filesystem::path tmp = std::filesystem::temp_directory_path(error);
        if (error || tmp.empty())
          tmp = "/tmp";
        const std::string top =
          (tmp / ("ompi.perideal." + std::to_string(::getpid()))).string();
        setenv("OMPI_MCA_orte_top_session_dir", top.c_str(), 0);
      }
    } // namespace



    namespace
    {
      /** The executable's revision, set once by main(). */
      std::string executable_revision = "unknown";
    } // namespace



    const char *
    version()
    {
      return PERIDEAL_VERSION;
    }



    const std::string &
    git_revision()
    {
      return executable_revision;
    }



    int
    main(int argc, char **argv, const char *git_revision)
    {
      executable_revision = git_revision;
      configure_single_process_start();
      try
        {
          dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
          const bool                               root =
            dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

          std::string filename;
          bool        print_parameters = false;
          RunOptions  options;
          for (int a = 1; a < argc; ++a)
            {
              const std::string arg = argv[a];
              if (arg == "--help" || arg == "-h")
                {
                  if (root)
                    std::cout << usage;
                  return 0;
                }
              else if (arg == "--print-parameters")
                print_parameters = true;
              else if (arg == "--restart" || arg == "--stop-after")
                {
                  const std::string value = a + 1 < argc ? argv[a + 1] : "";
                  char             *end   = nullptr;
                  const long        n     = arg == "--stop-after" ?
                                              std::strtol(value.c_str(), &end, 10) :
                                              0;
                  if (value.empty() || value[0] == '-' ||
                      (arg == "--stop-after" && (*end != '\0' || n < 1)))
                    {
                      if (root)
                        std::cerr << "perideal: error: " << arg
                                  << (arg == "--restart" ?
                                        " needs a directory" :
                                        " needs a positive number of "
                                        "checkpoints")
                                  << "\n\n"
                                  << usage;
                      return 1;
                    }
                  if ((arg == "--restart" && !options.restart.empty()) ||
                      (arg == "--stop-after" &&
                       options.stop_after_checkpoints > 0))
                    {
                      if (root)
                        std::cerr << "perideal: error: " << arg
                                  << " given twice\n\n"
                                  << usage;
                      return 1;
                    }
                  if (arg == "--restart")
                    options.restart = value;
                  else
                    options.stop_after_checkpoints = n;
                  ++a;
                }
              else if (!arg.empty() && arg[0] == '-')
                {
                  if (root)
                    std::cerr << "perideal: error: unknown option '" << arg
                              << "'\n\n"
                              << usage;
                  return 1;
                }
              else if (filename.empty())
                filename = arg;
              else
                {
                  if (root)
                    std::cerr << "perideal: error: more than one parameter "
                                 "file given\n\n"
                              << usage;
                  return 1;
                }
            }

          dealii::ParameterHandler prm;
          declare_all_parameters(prm);
          if (print_parameters)
            {
              if (root)
                prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
              return 0;
            }
          if (filename.empty())
            {
              if (root)
                std::cerr << "perideal: error: no parameter file given\n\n"
                          << usage;
              return 1;
            }

          try
            {
              // Again: MPI_Init reset SIGTERM to its default. From here
              // on SIGTERM and SIGINT stop the run cleanly (at the end of
              // the set-up or after a checkpoint).
              TimeIntegration::StopRequest::install();
              // A file at the size limit fails with EFBIG, reported by its
              // writer, instead of a SIGXFSZ that ends the process.
              std::signal(SIGXFSZ, SIG_IGN);
              // Variant entries {a|b} make a parameter study.
              const std::vector<std::string> varied =
                find_variant_entries(filename);
              if (!varied.empty() && !options.restart.empty())
                throw std::runtime_error(
                  "--restart resumes one run, not a parameter study");
              if (!varied.empty() && options.stop_after_checkpoints > 0)
                throw std::runtime_error(
                  "--stop-after stops one run, not a parameter study");
              if (std::find(varied.begin(), varied.end(), "Output/Directory") !=
                  varied.end())
                throw InputError("Output/Directory",
                                 "a parameter study cannot vary it: its runs "
                                 "go into run_NNN below the one directory "
                                 "given");
              if (!varied.empty())
                return run_parameter_study(filename, varied);
              read_parameter_file(prm, filename);
              return run_scene(prm, filename, options);
            }
          catch (const InputError &e)
            {
              if (root)
                std::cerr << "perideal: error in '" << filename
                          << "': " << e.what() << std::endl;
              return 1;
            }
          catch (const dealii::ExceptionBase &e)
            {
              if (root)
                std::cerr << "perideal: error: " << Base::exception_text(e)
                          << std::endl;
              return 1;
            }
          catch (const std::bad_alloc &)
            {
              // The last resort behind the memory estimate: on the process
              // that ran out, which need not be rank 0; the others may wait
              // in a collective operation, so a parallel run is aborted.
              std::cerr << "perideal: error in '" << filename
                        << "': out of memory while setting up or running "
                           "the scene; parameter 'Geometry/Subdivisions' "
                           "(with Global refinements and the horizon) sets "
                           "its size: see the memory estimate in the header"
                        << std::endl;
              if (dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) > 1)
                MPI_Abort(MPI_COMM_WORLD, 1);
              return 1;
            }
          catch (const std::exception &e)
            {
              if (root)
                std::cerr << "perideal: error: " << e.what() << std::endl;
              // HDF5's shutdown in MPI_Finalize would crash on a file it
              // failed to write: end here (the tables are flushed).
              if (IO::hdf5_left_open())
                {
                  std::cout.flush();
                  std::_Exit(1);
                }
              return 1;
            }
        }
      catch (const std::exception &e)
        {
          std::cerr << "perideal: error: " << e.what() << std::endl;
          return 1;
        }
    }
  } // namespace App
} // namespace perideal
