#ifndef perideal_tests_h
#  define perideal_tests_h

// The project's small equivalent of deal.II's tests/tests.h (which Debian
// does not install): deallog goes to the file "output" that the test
// driver compares with the NAME.output file through numdiff.

#  include <deal.II/base/logstream.h>
#  include <deal.II/base/multithread_info.h>
#  include <deal.II/base/parameter_handler.h>
#  include <deal.II/base/utilities.h>

#  include <cmath>
#  include <cstdlib>
#  include <fstream>
#  include <iomanip>
#  include <map>
#  include <sstream>
#  include <string>
#  include <vector>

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
  check(const bool         condition,
        const std::string &name,
        const std::string &detail = "")
  {
    if (condition)
      dealii::deallog << name << ": OK" << std::endl;
    else
      dealii::deallog << name << ": FAILED " << detail << std::endl;
    return condition;
  }

  /** Parameters of every model, read from a string in prm format. */
  inline void
  parse_from_string(dealii::ParameterHandler &prm, const std::string &text);

  /** A double with all its digits, for parameter values. */
  inline std::string
  to_string(const double value)
  {
    std::ostringstream out;
    out << std::setprecision(17) << value;
    return out.str();
  }

  /** Set "Subsection/Sub/Entry" = value. */
  inline void
  set_parameter(dealii::ParameterHandler &prm,
                const std::string        &path,
                const std::string        &value)
  {
    const std::vector<std::string> parts =
      dealii::Utilities::split_string_list(path, '/');
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      prm.enter_subsection(parts[i]);
    prm.set(parts.back(), value);
    for (unsigned int i = 0; i + 1 < parts.size(); ++i)
      prm.leave_subsection();
  }

  /** A CSV file with a header line as one map per row. */
  inline std::vector<std::map<std::string, double>>
  read_csv(const std::string &filename)
  {
    std::ifstream                              in(filename);
    std::string                                line;
    std::vector<std::map<std::string, double>> rows;
    if (!std::getline(in, line))
      return rows;
    const std::vector<std::string> header =
      dealii::Utilities::split_string_list(line, ',');
    while (std::getline(in, line))
      {
        const std::vector<std::string> v =
          dealii::Utilities::split_string_list(line, ',');
        std::map<std::string, double> row;
        for (unsigned int c = 0; c < header.size() && c < v.size(); ++c)
          row[header[c]] = std::stod(v[c]);
        rows.push_back(row);
      }
    return rows;
  }

  /**
   * Series solution of the 1D bar of Warren et al. (2009) section 4.2:
   * fixed at 0, free at l, initial velocity 100 x / l. Returns u and v.
   */
  inline std::pair<double, double>
  bar_series(const double x, const double t, const double c, const double l)
  {
    double u = 0, v = 0;
    for (unsigned int n = 1; n <= 400; ++n)
      {
        const double k = (2. * n - 1.) * M_PI;
        const double a = 1600. * l * std::sin(k / 2.) / (c * k * k * k) *
                         std::sin(k * x / (2. * l));
        const double omega = c * k / (2. * l);
        u += a * std::sin(omega * t);
        v += a * omega * std::cos(omega * t);
      }
    return {u, v};
  }
} // namespace perideal_tests

#endif

#include <perideal/io/application.h>

namespace perideal_tests
{
  inline void
  parse_from_string(dealii::ParameterHandler &prm, const std::string &text)
  {
    perideal::IO::declare_all_parameters(prm);
    prm.parse_input_from_string(text);
  }
} // namespace perideal_tests

#include <perideal/io/run_parameters.h>
#include <perideal/pd/pd_problem.h>

#include <deal.II/base/timer.h>

#include <iostream>
#include <memory>

namespace perideal_tests
{
  /** A peridynamic problem built from @p prm, its timer silenced. */
  struct QuietProblem
  {
    explicit QuietProblem(dealii::ParameterHandler &prm,
                          const MPI_Comm            comm = MPI_COMM_WORLD)
      : timer(sink, dealii::TimerOutput::never, dealii::TimerOutput::wall_times)
    {
      run.parse_parameters(prm);
      problem = std::make_unique<perideal::PD::PeridynamicProblem>(prm,
                                                                   run,
                                                                   timer,
                                                                   comm);
    }

    perideal::IO::RunParameters                       run;
    std::ostringstream                                sink;
    dealii::TimerOutput                               timer;
    std::unique_ptr<perideal::PD::PeridynamicProblem> problem;
  };

  /**
   * Run the scene of the parameter file @p file through the application
   * (as the executable does) with "Subsection/Entry" overrides, no field
   * files, no screen output. Returns the exit code.
   */
  inline int
  run_scene_quietly(
    const std::string                                      &file,
    const std::vector<std::pair<std::string, std::string>> &overrides)
  {
    dealii::ParameterHandler prm;
    perideal::IO::declare_all_parameters(prm);
    perideal::IO::read_parameter_file(prm, file);
    set_parameter(prm, "Output/Field formats", "none");
    set_parameter(prm, "Output/Progress interval", "0");
    set_parameter(prm, "Output/Print timing summary", "false");
    for (const auto &o : overrides)
      set_parameter(prm, o.first, o.second);
    std::ostringstream silent;
    auto              *old  = std::cout.rdbuf(silent.rdbuf());
    const int          code = perideal::IO::run_scene(prm, file);
    std::cout.rdbuf(old);
    return code;
  }
} // namespace perideal_tests
