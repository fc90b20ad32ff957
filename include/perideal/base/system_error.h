#ifndef perideal_base_system_error_h
#define perideal_base_system_error_h

#include <cstring>
#include <string>

namespace perideal
{
  namespace Base
  {
    /**
     * ": <the system's reason>" for the errno value @p error (": No space
     * left on device", ": File too large"), or "" for 0: the tail of every
     * message about a file that could not be written.
     */
    inline std::string
    system_reason(const int error)
    {
      return error != 0 ? std::string(": ") + std::strerror(error) :
                          std::string();
    }
  } // namespace Base
} // namespace perideal

#endif
