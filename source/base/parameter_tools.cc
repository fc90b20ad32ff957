#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace perideal
{
  namespace Base
  {
    std::string
    exception_text(const dealii::ExceptionBase &e)
    {
      std::ostringstream info;
      e.print_info(info);
      std::string text = dealii::Utilities::trim(info.str());
      // deal.II indents continuation lines; keep the message compact.
      std::string compact;
      bool        space = false;
      for (const char c : text)
        {
          if (c == '\n' || c == ' ' || c == '\t')
            space = true;
          else
            {
              if (space && !compact.empty())
                compact += ' ';
              compact += c;
              space = false;
            }
        }
      return compact;
    }



    std::string
    to_string(const double value)
    {
      for (int digits = 6; digits < 17; ++digits)
        {
          std::ostringstream out;
          out << std::setprecision(digits) << value;
          if (std::stod(out.str()) == value)
            return out.str();
        }
      std::ostringstream out;
      out << std::setprecision(17) << value;
      return out.str();
    }



    std::string
    to_string(const dealii::Point<3> &point)
    {
      return to_string(point[0]) + ", " + to_string(point[1]) + ", " +
             to_string(point[2]);
    }



    std::string
    to_string(const std::vector<dealii::BoundingBox<3>> &boxes)
    {
      std::string text;
      for (const auto &box : boxes)
        {
          const auto &[lo, hi] = box.get_boundary_points();
          text += text.empty() ? "" : "; ";
          for (unsigned int d = 0; d < 6; ++d)
            text += (d > 0 ? "," : "") + to_string(d < 3 ? lo[d] : hi[d - 3]);
        }
      return text;
    }



    std::vector<double>
    parse_doubles(const std::string &text,
                  const std::string &parameter,
                  const unsigned int n_expected,
                  const char         separator)
    {
      std::vector<double> values;
      for (const std::string &piece :
           dealii::Utilities::split_string_list(text, separator))
        {
          std::istringstream in(piece);
          double             value;
          std::string        rest;
          if (!(in >> value) || (in >> rest) || !std::isfinite(value))
            throw InputError(parameter,
                             "'" + piece + "' in '" + text +
                               "' is not a number");
          values.push_back(value);
        }
      if (n_expected > 0 && values.size() != n_expected)
        throw InputError(parameter,
                         "expected " + std::to_string(n_expected) +
                           " numbers separated by '" +
                           std::string(1, separator) + "', got '" + text + "'");
      return values;
    }



    dealii::Point<3>
    parse_point(const std::string &text, const std::string &parameter)
    {
      const std::vector<double> v = parse_doubles(text, parameter, 3);
      return dealii::Point<3>(v[0], v[1], v[2]);
    }



    std::vector<dealii::BoundingBox<3>>
    parse_boxes(const std::string &text, const std::string &parameter)
    {
      std::vector<dealii::BoundingBox<3>> boxes;
      for (const std::string &box :
           dealii::Utilities::split_string_list(text, ';'))
        {
          if (box.empty())
            continue;
          const std::vector<double> v = parse_doubles(box, parameter, 6);
          dealii::Point<3>          lo, hi;
          for (unsigned int d = 0; d < 3; ++d)
            {
              lo[d] = std::min(v[d], v[d + 3]);
              hi[d] = std::max(v[d], v[d + 3]);
            }
          boxes.emplace_back(std::make_pair(lo, hi));
        }
      return boxes;
    }



    std::map<std::string, double>
    parse_constants(const std::string &text, const std::string &parameter)
    {
      std::map<std::string, double> constants;
      for (const std::string &entry :
           dealii::Utilities::split_string_list(text, ','))
        {
          if (entry.empty())
            continue;
          const auto eq = entry.find('=');
          if (eq == std::string::npos)
            throw InputError(parameter,
                             "'" + entry + "' is not of the form name=value");
          const std::string name = dealii::Utilities::trim(entry.substr(0, eq));
          // muparser's rules for a name; x, y, z and t are the variables.
          const bool valid =
            !name.empty() && (std::isalpha(name[0]) || name[0] == '_') &&
            std::all_of(name.begin(), name.end(), [](const char c) {
              return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
            });
          if (!valid)
            throw InputError(parameter,
                             "'" + name +
                               "' is not a constant's name (a letter or _, "
                               "then letters, digits or _)");
          if (name == "x" || name == "y" || name == "z" || name == "t")
            throw InputError(parameter,
                             "'" + name +
                               "' is a variable of the functions (x, y, z, "
                               "t), not a name for a constant");
          if (constants.count(name) != 0)
            throw InputError(parameter,
                             "the constant '" + name + "' is given twice");
          const std::vector<double> value =
            parse_doubles(entry.substr(eq + 1), parameter, 1);
          constants[name] = value[0];
        }
      return constants;
    }



    std::unique_ptr<dealii::FunctionParser<3>>
    make_function(const std::string                   &expression,
                  const std::map<std::string, double> &constants,
                  const unsigned int                   n_components,
                  const std::string                   &parameter,
                  const bool                           time_dependent)
    {
      const std::vector<std::string> components =
        dealii::Utilities::split_string_list(expression, ';');
      if (components.size() != n_components)
        throw InputError(parameter,
                         "'" + expression + "' has " +
                           std::to_string(components.size()) +
                           " components separated by ';', expected " +
                           std::to_string(n_components));
      auto function = std::make_unique<dealii::FunctionParser<3>>(n_components);
      // deal.II prints muparser's diagnostics to std::cerr before throwing;
      // the error message below says the same in one line.
      std::ostringstream muted;
      std::streambuf    *cerr_buffer = std::cerr.rdbuf(muted.rdbuf());
      try
        {
          function->initialize(time_dependent ? "x,y,z,t" : "x,y,z",
                               components,
                               constants,
                               time_dependent);
          // muparser compiles lazily: evaluate once so that errors show now.
          dealii::Vector<double> value(n_components);
          function->vector_value(dealii::Point<3>(), value);
          std::cerr.rdbuf(cerr_buffer);
        }
      catch (const dealii::ExceptionBase &e)
        {
          std::cerr.rdbuf(cerr_buffer);
          std::ostringstream info;
          e.print_info(info);
          throw InputError(parameter,
                           "cannot evaluate '" + expression +
                             "' (variables x, y, z" +
                             (time_dependent ? ", t" : "") +
                             "; constants from the matching 'constants' "
                             "entry): " +
                             dealii::Utilities::trim(info.str()));
        }
      catch (...)
        {
          // muparser's own error type (a constant it refuses, such as the
          // name of one of its functions) is not a std::exception.
          std::cerr.rdbuf(cerr_buffer);
          throw InputError(parameter,
                           "cannot evaluate '" + expression +
                             "': muparser refused it or one of the "
                             "constants from the matching 'constants' entry "
                             "(a constant may not be named like a function, "
                             "such as sin or exp)");
        }
      return function;
    }
  } // namespace Base
} // namespace perideal
