#ifndef perideal_tests_h
#define perideal_tests_h

// The project's small equivalent of deal.II's tests/tests.h (which Debian
// does not install): deallog goes to the file "output" that the test
// driver compares with the NAME.output file through numdiff.

#include <deal.II/base/logstream.h>
#include <deal.II/base/multithread_info.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <string>

namespace perideal_tests
{
  inline std::ofstream &
  logfile()
  {
    static std::ofstream file("output");
    return file;
  }

  /** Attach deallog to "output" with a fixed precision and no console. */
  inline void
  initlog(const unsigned int precision = 6)
  {
    dealii::deallog.attach(logfile());
    dealii::deallog.depth_console(0);
    logfile() << std::setprecision(precision);
    dealii::deallog << std::setprecision(precision);
  }

  /** Log "name: OK" or "name: FAILED (detail)"; the .output file holds
   * only OK lines, so a failed check fails the comparison. */
  inline bool
  check(const bool condition, const std::string &name, const std::string &detail = "")
  {
    if (condition)
      dealii::deallog << name << ": OK" << std::endl;
    else
      dealii::deallog << name << ": FAILED " << detail << std::endl;
    return condition;
  }
} // namespace perideal_tests

#endif
