#ifndef perideal_app_structured_input_h
#define perideal_app_structured_input_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace perideal
{
  namespace App
  {
    /**
     * Read @p filename, in deal.II's JSON (.json) or XML (.xml) parameter
     * format, into @p prm. deal.II's readers say only which value failed
     * against which pattern (or which name is not declared), and a file
     * that does not parse is reported as `<unspecified file>(line)`. Here
     * a failure is a std::runtime_error that names the file and either
     * the entry by its path (Subsection/Entry) with its value, or the
     * line where the file stops parsing.
     */
    void
    read_structured_parameter_file(dealii::ParameterHandler &prm,
                                   const std::string        &filename);
  } // namespace App
} // namespace perideal

#endif
