#ifndef perideal_tests_h
#define perideal_tests_h

// The project's small equivalent of deal.II's tests/tests.h (which Debian
// does not install): deallog goes to the file "output" that the test
// driver compares with the NAME.output file through numdiff.

#include <deal.II/base/logstream.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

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

  /** RMS errors of u_x and v_x of one probe against bar_series(). */
  struct BarProbeErrors
  {
    double       x = 0, rms_u = 0, rms_v = 0;
    unsigned int n = 0;
  };

  /**
   * The RMS difference over time of u_x and v_x of probe @p p in the rows
   * of a probes.csv from bar_series() at the probe's reference x, each
   * relative to the series' maximum magnitude; printed.
   */
  inline BarProbeErrors
  bar_probe_errors(const std::vector<std::map<std::string, double>> &rows,
                   const unsigned int                                p,
                   const double                                      c,
                   const double                                      l)
  {
    BarProbeErrors e;
    double         eu = 0, ev = 0, mu = 0, mv = 0;
    for (const auto &r : rows)
      if (r.at("probe") == p)
        {
          e.x              = r.at("x");
          const auto exact = bar_series(e.x, r.at("time"), c, l);
          eu += std::pow(r.at("u_x") - exact.first, 2);
          ev += std::pow(r.at("v_x") - exact.second, 2);
          mu = std::max(mu, std::abs(exact.first));
          mv = std::max(mv, std::abs(exact.second));
          ++e.n;
        }
    e.rms_u = std::sqrt(eu / e.n) / mu;
    e.rms_v = std::sqrt(ev / e.n) / mv;
    std::cout << "probe at x = " << e.x << ": RMS error u_x " << 100 * e.rms_u
              << "%, v_x " << 100 * e.rms_v << "% of max" << std::endl;
    return e;
  }

  /** The quantity a probes.csv column belongs to: its scale is the largest
   * magnitude of all its components (a component zero by symmetry carries
   * only round-off). */
  inline std::string
  probe_quantity(const std::string &column)
  {
    if (column.rfind("sigma_", 0) == 0 || column == "von_mises")
      return "stress";
    for (const std::string prefix : {"u_", "v_", "E_"})
      if (column.rfind(prefix, 0) == 0)
        return prefix;
    return column;
  }

  /**
   * The largest difference between two probes.csv tables, relative to the
   * scale of each column's quantity; infinity if the tables differ in
   * size or one is empty.
   */
  inline double
  probe_difference(const std::string &file_a, const std::string &file_b)
  {
    const auto a = read_csv(file_a);
    const auto b = read_csv(file_b);
    if (a.empty() || a.size() != b.size())
      return std::numeric_limits<double>::infinity();
    std::map<std::string, double> scale;
    for (const auto &row : a)
      for (const auto &[key, value] : row)
        scale[probe_quantity(key)] =
          std::max(scale[probe_quantity(key)], std::abs(value));
    double worst = 0;
    for (unsigned int k = 0; k < a.size(); ++k)
      for (const auto &[key, value] : a[k])
        worst = std::max(worst,
                         std::abs(value - b[k].at(key)) /
                           std::max(scale[probe_quantity(key)], 1e-300));
    return worst;
  }
} // namespace perideal_tests


#include <perideal/app/application.h>

namespace perideal_tests
{
  inline void
  parse_from_string(dealii::ParameterHandler &prm, const std::string &text)
  {
    perideal::App::declare_all_parameters(prm);
    prm.parse_input_from_string(text);
  }
} // namespace perideal_tests

#include <perideal/app/simulation.h>
#include <perideal/fem/fe_region.h>
#include <perideal/io/output_parameters.h>
#include <perideal/pd/pd_region.h>
#include <perideal/time_integration/integrator.h>
#include <perideal/time_integration/time_loop.h>

#include <deal.II/base/timer.h>

#include <iostream>
#include <memory>
#include <random>

namespace perideal_tests
{
  /** The time loop's parameters and the output directory of a scene. */
  struct RunParameters : perideal::TimeIntegration::TimeLoopParameters
  {
    std::string output_directory;

    void
    parse_parameters(dealii::ParameterHandler &prm)
    {
      TimeLoopParameters::parse_parameters(prm);
      perideal::IO::OutputParameters output;
      output.parse_parameters(prm);
      output_directory = output.directory;
    }
  };

  /**
   * The executable's simulation (App::Simulation) of one region of type
   * RegionType, peridynamic or finite element, whatever "Simulation/Model"
   * says: the regions, the integrator and the writers, for tests that step
   * a scene by hand and inspect it. initialize() creates the output
   * directory and opens the tables, as a run does.
   */
  template <typename RegionType>
  class Problem
  {
  public:
    Problem(dealii::ParameterHandler &prm,
            dealii::TimerOutput      &timer,
            const MPI_Comm            comm = MPI_COMM_WORLD)
      : comm(comm)
    {
      set_parameter(
        prm,
        "Simulation/Model",
        std::is_same_v<RegionType, perideal::PD::PeridynamicRegion> ? "pd" :
                                                                      "fem");
      output.parse_parameters(prm);
      simulation =
        std::make_unique<perideal::App::Simulation>(prm, timer, comm);
      if constexpr (std::is_same_v<RegionType, perideal::PD::PeridynamicRegion>)
        region = simulation->pd_region();
      else
        region = simulation->fe_region();
    }

    void
    initialize(const double dt)
    {
      if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        std::filesystem::create_directories(output.directory);
      simulation->open_output(output);
      integrator().initialize(dt);
    }
    perideal::TimeIntegration::StabilityReport
    advance(const double time, const double dt)
    {
      return integrator().advance(time, dt);
    }
    /** Probes, statistics and fields of the current step. */
    void
    write_output(const unsigned int step,
                 const double       time,
                 const double       dt,
                 const double       wall_time)
    {
      simulation->write_output(step, time, dt, wall_time, true);
    }
    double
    stable_time_step(dealii::ConditionalOStream &out) const
    {
      return region->stable_time_step(out);
    }
    double
    kinetic_energy(const double dt)
    {
      return integrator().kinetic_energy(*region, dt);
    }
    double
    strain_energy() const
    {
      return region->strain_energy();
    }
    double
    external_work() const
    {
      return simulation->get_integrator().external_work(*region);
    }
    std::vector<perideal::TimeIntegration::ProbeSample>
    probe_samples() const
    {
      return region->probe_samples();
    }
    /** The region's field frame of the current step. */
    void
    field_frame(perideal::TimeIntegration::FieldFrame &frame) const
    {
      region->field_frame(frame);
    }
    perideal::TimeIntegration::Integrator &
    integrator()
    {
      return simulation->get_integrator();
    }

    // Peridynamic regions only.
    perideal::PD::CorrespondenceModel &
    get_model()
    {
      return region->get_model();
    }
    const perideal::Damage::BondFailure &
    get_bond_failure() const
    {
      return region->get_bond_failure();
    }
    unsigned long
    n_broken_bonds() const
    {
      return region->n_broken_bonds();
    }
    const perideal::PD::Fragments &
    get_fragments() const
    {
      return region->get_fragments();
    }

  private:
    MPI_Comm                                   comm;
    perideal::IO::OutputParameters             output;
    std::unique_ptr<perideal::App::Simulation> simulation;
    RegionType                                *region = nullptr;
  };

  using PDProblem = Problem<perideal::PD::PeridynamicRegion>;
  using FEProblem = Problem<perideal::FEM::FiniteElementRegion>;

  /** Receives the output steps and writes nothing. */
  struct NoOutput : perideal::TimeIntegration::Observer
  {
    void
    write_output(const unsigned int,
                 const double,
                 const double,
                 const double,
                 const bool) override
    {}
  };

  /** The executable's time loop on @p problem, without output. */
  template <typename RegionType>
  perideal::TimeIntegration::RunSummary
  run_time_loop(Problem<RegionType>        &problem,
                const RunParameters        &run,
                dealii::ConditionalOStream &out)
  {
    NoOutput none;
    return perideal::TimeIntegration::run_time_loop(problem.integrator(),
                                                    run,
                                                    none,
                                                    out);
  }

  /** A peridynamic problem built from @p prm, its timer silenced. */
  struct QuietProblem
  {
    explicit QuietProblem(dealii::ParameterHandler &prm,
                          const MPI_Comm            comm = MPI_COMM_WORLD)
      : timer(sink, dealii::TimerOutput::never, dealii::TimerOutput::wall_times)
    {
      run.parse_parameters(prm);
      problem = std::make_unique<PDProblem>(prm, timer, comm);
    }

    /** Initialise the problem at half its stable estimate (not printed);
     * returns the step. */
    double
    start_at_half_stable_step()
    {
      std::ostringstream         sink;
      dealii::ConditionalOStream quiet(sink, false);
      const double               dt = 0.5 * problem->stable_time_step(quiet);
      problem->initialize(dt);
      return dt;
    }

    /** Velocities of independent normal components (mean 0, deviation
     * @p sigma) at every owned node, from the generator seeded with
     * @p seed. */
    void
    set_random_velocities(const unsigned int seed, const double sigma)
    {
      perideal::PD::CorrespondenceModel &model = problem->get_model();
      std::mt19937                       rng(seed);
      std::normal_distribution<double>   r(0., sigma);
      for (unsigned int i = 0; i < model.get_nodes().n_owned; ++i)
        for (unsigned int d = 0; d < 3; ++d)
          model.velocity[i][d] = r(rng);
    }

    RunParameters              run;
    std::ostringstream         sink;
    dealii::TimerOutput        timer;
    std::unique_ptr<PDProblem> problem;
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
    perideal::App::declare_all_parameters(prm);
    perideal::App::read_parameter_file(prm, file);
    set_parameter(prm, "Output/Field formats", "none");
    set_parameter(prm, "Output/Progress interval", "0");
    set_parameter(prm, "Output/Print timing summary", "false");
    for (const auto &o : overrides)
      set_parameter(prm, o.first, o.second);
    std::ostringstream silent;
    auto              *old  = std::cout.rdbuf(silent.rdbuf());
    const int          code = perideal::App::run_scene(prm, file);
    std::cout.rdbuf(old);
    return code;
  }
} // namespace perideal_tests

#endif
