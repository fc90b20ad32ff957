#ifndef perideal_base_parameter_tools_h
#define perideal_base_parameter_tools_h

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/exceptions.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/point.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace perideal
{
  namespace Base
  {
    /** The additional information of a deal.II exception, trimmed and on
     * one line. */
    std::string
    exception_text(const dealii::ExceptionBase &e);

    /**
     * A number as a parameter default: the shortest text that reads back
     * as the same double (1e-06, 0.5, 100), so that a default is written
     * once, as the member's initial value, and declared from it.
     */
    std::string
    to_string(const double value);

    /** "x, y, z", as parse_point() reads it. */
    std::string
    to_string(const dealii::Point<3> &point);

    /** "x0,y0,z0,x1,y1,z1; ...", as parse_boxes() reads it. */
    std::string
    to_string(const std::vector<dealii::BoundingBox<3>> &boxes);

    /**
     * Split @p text at @p separator and convert every piece to a double.
     * With @p n_expected > 0 the count must match. Errors name @p parameter.
     */
    std::vector<double>
    parse_doubles(const std::string &text,
                  const std::string &parameter,
                  const unsigned int n_expected = 0,
                  const char         separator  = ',');

    /** Three comma-separated numbers as a point. */
    dealii::Point<3>
    parse_point(const std::string &text, const std::string &parameter);

    /**
     * A semicolon-separated list of boxes "x0,y0,z0,x1,y1,z1"; the corners
     * may come in any order. An empty text gives no boxes.
     */
    std::vector<dealii::BoundingBox<3>>
    parse_boxes(const std::string &text, const std::string &parameter);

    /** "a=1, b=2.5" into a map of constants for function expressions. */
    std::map<std::string, double>
    parse_constants(const std::string &text, const std::string &parameter);

    /**
     * A vector-valued function of x, y, z (and t if @p time_dependent) from
     * a muparser expression with components separated by ';'. The
     * expression is evaluated once here so that a syntax error or an
     * unknown name stops the run before the first step, naming
     * @p parameter.
     */
    std::unique_ptr<dealii::FunctionParser<3>>
    make_function(const std::string                   &expression,
                  const std::map<std::string, double> &constants,
                  const unsigned int                   n_components,
                  const std::string                   &parameter,
                  const bool                           time_dependent = true);
  } // namespace Base
} // namespace perideal

#endif
