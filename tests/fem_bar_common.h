#ifndef perideal_tests_fem_bar_common_h
#define perideal_tests_fem_bar_common_h

// Helpers of the finite element bar tests: build a finite element region
// from parameter text and step it by hand, keeping the probe histories.

#include <perideal/app/application.h>
#include <perideal/time_integration/region.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include "tests.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace perideal_tests
{
  /** Probe samples at each step (index = step). */
  using History =
    std::vector<std::vector<perideal::TimeIntegration::ProbeSample>>;

  /** Parameters: the declarations of the executable, then @p text. */
  inline void
  read_parameters(dealii::ParameterHandler &prm,
                  const std::string        &text,
                  const std::string        &file = "")
  {
    perideal::App::declare_all_parameters(prm);
    if (!file.empty())
      prm.parse_input(file);
    prm.parse_input_from_string(text);
  }

  /**
   * Run @p n_steps steps of size @p dt (0: the Simulation/Time step) on
   * @p comm and return the probe history (on every rank of @p comm).
   */
  inline History
  run_problem(dealii::ParameterHandler &prm,
              const MPI_Comm            comm,
              unsigned int              n_steps = 0,
              double                    dt      = 0)
  {
    perideal_tests::RunParameters run;
    run.parse_parameters(prm);
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      std::filesystem::create_directories(run.output_directory);
    dealii::TimerOutput       timer(comm,
                              std::cout,
                              dealii::TimerOutput::never,
                              dealii::TimerOutput::wall_times);
    perideal_tests::FEProblem problem(prm, timer, comm);
    if (dt == 0)
      dt = run.time_step;
    if (n_steps == 0)
      n_steps = static_cast<unsigned int>(std::round(run.end_time / dt));
    History history;
    problem.initialize(dt);
    history.push_back(problem.probe_samples());
    for (unsigned int step = 0; step < n_steps; ++step)
      {
        problem.advance(step * dt, dt);
        history.push_back(problem.probe_samples());
      }
    return history;
  }
} // namespace perideal_tests

#endif
