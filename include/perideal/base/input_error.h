#ifndef perideal_base_input_error_h
#define perideal_base_input_error_h

#include <stdexcept>
#include <string>

namespace perideal
{
  /**
   * Bad user input: a parameter value that is malformed or out of range. The
   * message names the parameter and what is allowed; the executable prints
   * it and exits with code 1 before any simulation starts.
   */
  class InputError : public std::runtime_error
  {
  public:
    InputError(const std::string &parameter, const std::string &message)
      : std::runtime_error("parameter '" + parameter + "': " + message)
    {}
  };

  /** Throw an InputError for @p parameter unless @p condition holds. */
  inline void
  require(const bool         condition,
          const std::string &parameter,
          const std::string &message)
  {
    if (!condition)
      throw InputError(parameter, message);
  }
} // namespace perideal

#endif
