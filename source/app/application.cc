#include <perideal/app/application.h>
#include <perideal/app/parameter_study.h>
#include <perideal/app/simulation.h>
#include <perideal/base/input_error.h>
#include <perideal/geometry/boundary_conditions.h>
#include <perideal/geometry/probe_points.h>
#include <perideal/geometry/scene.h>
#include <perideal/io/output_parameters.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/time_integration/time_loop.h>
#include <perideal/version.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/exceptions.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace perideal
{
  namespace App
  {
    namespace
    {
      const char *usage =
        "Usage: perideal [options] [file.prm]\n"
        "\n"
        "Runs the scene described by the parameter file file.prm. Variant\n"
        "entries (set Horizon factor = {2.015 | 3.015}) make a parameter\n"
        "study: every combination runs into Output/Directory/run_NNN and\n"
        "Output/Directory/study.csv gets a row per run.\n"
        "\n"
        "Options:\n"
        "  --help               print this text and exit\n"
        "  --print-parameters   print every parameter with its default and\n"
        "                       documentation in prm format and exit\n";

      /** The additional information of a deal.II exception, trimmed. */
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



    void
    read_parameter_file(dealii::ParameterHandler &prm,
                        const std::string        &filename)
    {
      {
        std::ifstream in(filename);
        if (!in)
          throw std::runtime_error("cannot open the parameter file '" +
                                   filename + "'");
      }
      try
        {
          prm.parse_input(filename);
        }
      catch (const dealii::ExceptionBase &e)
        {
          throw std::runtime_error("in the parameter file '" + filename +
                                   "': " + exception_text(e));
        }
    }



    namespace
    {
      /** Header, simulation, output directory and time loop of run_scene(). */
      RunResult
      run_simulation(dealii::ParameterHandler                  &prm,
                     const std::string                         &filename,
                     const IO::OutputParameters                &output,
                     const TimeIntegration::TimeLoopParameters &loop,
                     dealii::TimerOutput                       &timer,
                     dealii::ConditionalOStream                &pcout)
      {
        dealii::Timer  wall;
        RunResult      result;
        const MPI_Comm comm = MPI_COMM_WORLD;
        pcout << "PeriDeal " << PERIDEAL_VERSION << " (git "
              << PERIDEAL_GIT_REVISION << ")\n"
              << "  input                  " << filename << "\n"
              << "  MPI processes          "
              << dealii::Utilities::MPI::n_mpi_processes(comm) << "\n"
              << "  threads per process    "
              << dealii::MultithreadInfo::n_threads() << "\n"
              << "  model                  ";
        prm.enter_subsection("Simulation");
        pcout << prm.get("Model") << "\n";
        prm.leave_subsection();

        std::unique_ptr<Simulation> simulation;
        {
          dealii::TimerOutput::Scope scope(timer, "setup");
          simulation = std::make_unique<Simulation>(prm, timer, comm);
        }
        pcout << simulation->size_summary();
        for (const std::string &w : simulation->warnings())
          pcout << "  warning: " << w << "\n";

        // Only a fully checked input gets an output directory.
        if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
          {
            try
              {
                std::filesystem::create_directories(output.directory);
              }
            catch (const std::filesystem::filesystem_error &e)
              {
                throw InputError("Output/Directory",
                                 "cannot create '" + output.directory +
                                   "': " + e.code().message());
              }
            std::filesystem::copy_file(
              filename,
              output.directory + "/input.prm",
              std::filesystem::copy_options::overwrite_existing);
            std::ofstream all(output.directory + "/parameters.prm");
            prm.print_parameters(all, dealii::ParameterHandler::ShortPRM);
          }
        pcout << "  output directory       " << output.directory << "\n";
        simulation->open_output(output);

        const TimeIntegration::RunSummary summary =
          TimeIntegration::run_time_loop(simulation->get_integrator(),
                                         loop,
                                         *simulation,
                                         pcout);
        result.summary         = summary;
        result.n_nodes         = simulation->n_nodes();
        result.last_statistics = simulation->last_statistics();
        result.wall_time       = wall.wall_time();
        if (!summary.stable)
          {
            std::cerr << "perideal: " << summary.message << std::endl;
            result.exit_code = 2;
            return result;
          }
        if (summary.n_step_changes > 0)
          pcout << "  time step: followed the stable estimate down "
                << summary.n_step_changes << " times, from "
                << summary.time_step << " s to " << summary.final_time_step
                << " s\n";
        if (loop.energy_tolerance > 0)
          pcout << "  energy balance: largest growth "
                << summary.largest_energy_growth
                << " of the energy in play (Simulation/Energy tolerance "
                << loop.energy_tolerance << ")\n";
        pcout << "done: " << summary.n_steps << " steps to t = " << summary.time
              << " s" << std::endl;
        return result;
      }
    } // namespace



    int
    run_scene(dealii::ParameterHandler &prm, const std::string &filename)
    {
      return run_scene_with_result(prm, filename).exit_code;
    }



    RunResult
    run_scene_with_result(dealii::ParameterHandler &prm,
                          const std::string        &filename)
    {
      const MPI_Comm             comm = MPI_COMM_WORLD;
      dealii::ConditionalOStream pcout(
        std::cout, dealii::Utilities::MPI::this_mpi_process(comm) == 0);

      IO::OutputParameters output;
      output.parse_parameters(prm);
      TimeIntegration::TimeLoopParameters loop;
      loop.parse_parameters(prm);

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
            result = run_simulation(prm, filename, output, loop, timer, pcout);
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



    int
    main(int argc, char **argv)
    {
      try
        {
          dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
          const bool                               root =
            dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;

          std::string filename;
          bool        print_parameters = false;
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
              // Variant entries {a|b} make a parameter study.
              const std::vector<std::string> varied =
                find_variant_entries(filename);
              if (!varied.empty())
                return run_parameter_study(filename, varied);
              read_parameter_file(prm, filename);
              return run_scene(prm, filename);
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
                std::cerr << "perideal: error: " << exception_text(e)
                          << std::endl;
              return 1;
            }
          catch (const std::exception &e)
            {
              if (root)
                std::cerr << "perideal: error: " << e.what() << std::endl;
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
