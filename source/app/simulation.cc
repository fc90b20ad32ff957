#include <perideal/app/setup_checks.h>
#include <perideal/app/simulation.h>
#include <perideal/base/collective_error.h>
#include <perideal/base/input_error.h>
#include <perideal/time_integration/central_difference.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace perideal
{
  namespace App
  {
    namespace
    {
      const std::string mesh_digest_mark = "# mesh file digest ";

      /**
       * A mesh file is part of the physics a checkpoint holds, though its
       * name may stay: the line "# mesh file digest H" (FNV-1a of its
       * bytes) for the checkpoint's parameters, or nothing for a box. A
       * comment, so that the parameter comparison passes it by.
       */
      std::string
      mesh_digest_line(dealii::ParameterHandler &prm)
      {
        prm.enter_subsection("Geometry");
        const bool        from_file = prm.get("Mesh source") == "file";
        const std::string file      = prm.get("Mesh file");
        prm.leave_subsection();
        if (!from_file)
          return "";
        std::ifstream in(file, std::ios::binary);
        std::uint64_t hash = 14695981039346656037ull;
        char          block[1 << 16];
        while (in.read(block, sizeof(block)) || in.gcount() > 0)
          for (std::streamsize k = 0; k < in.gcount(); ++k)
            {
              hash ^= static_cast<unsigned char>(block[k]);
              hash *= 1099511628211ull;
            }
        std::ostringstream line;
        line << mesh_digest_mark << std::hex << hash << "\n";
        return line.str();
      }

      /** The digest line of @p parameters, or "". */
      std::string
      mesh_digest_of(const std::string &parameters)
      {
        const std::size_t at = parameters.find(mesh_digest_mark);
        return at == std::string::npos ?
                 std::string() :
                 parameters.substr(at, parameters.find('\n', at) - at);
      }
    } // namespace



    void
    Simulation::declare_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Simulation");
      prm.declare_entry("Model",
                        "pd",
                        dealii::Patterns::Selection("pd|fem|coupled"),
                        "pd: the whole body is peridynamic (correspondence "
                        "model); fem: the whole body is finite elements; "
                        "coupled: peridynamics in Coupling/PD zone, finite "
                        "elements elsewhere, blended across an overlap.");
      prm.leave_subsection();
      PD::PeridynamicRegion::declare_parameters(prm);
      FEM::FiniteElementRegion::declare_parameters(prm);
      Coupling::OverlapCoupling::declare_parameters(prm);
    }



    Simulation::Simulation(dealii::ParameterHandler &prm,
                           dealii::TimerOutput      &timer,
                           const MPI_Comm            comm)
      : comm(comm)
      , timer(timer)
    {
      // Memory and initial/boundary values, before any large allocation.
      check_scene_at_setup(prm, comm, std::cout);
      prm.enter_subsection("Simulation");
      model_name = prm.get("Model");
      prm.leave_subsection();
      {
        std::ostringstream all;
        prm.print_parameters(all, dealii::ParameterHandler::ShortPRM);
        parameters_text = all.str() + mesh_digest_line(prm);
      }
      refuse_entries_of_other_models(prm);
      std::vector<TimeIntegration::Link *> links;
      if (model_name == "fem")
        {
          fe = std::make_unique<FEM::FiniteElementRegion>(prm, timer, comm);
          regions.push_back(fe.get());
        }
      else if (model_name == "pd")
        {
          pd = std::make_unique<PD::PeridynamicRegion>(prm, timer, comm);
          regions.push_back(pd.get());
        }
      else
        {
          // The finite elements first: the slaved nodes live where their
          // cells do, and the integrator updates the source first.
          overlap =
            std::make_unique<Coupling::OverlapCoupling>(prm, timer, comm);
          fe = std::make_unique<FEM::FiniteElementRegion>(
            prm, timer, comm, &overlap->fe_subdomain());
          pd = std::make_unique<PD::PeridynamicRegion>(
            prm, timer, comm, &overlap->pd_subdomain(*fe));
          overlap->connect(*pd, *fe);
          regions = {fe.get(), pd.get()};
          links   = {overlap.get()};
          check_boundary_conditions(prm);
        }
      integrator =
        std::make_unique<TimeIntegration::Integrator>(regions, comm, links);

      // Probes in input order, from the region that has each.
      std::vector<unsigned int> next(regions.size(), 0);
      const unsigned int        n_probes = overlap ?
                                             overlap->probe_in_pd().size() :
                                             regions[0]->probe_samples().size();
      for (unsigned int p = 0; p < n_probes; ++p)
        {
          const unsigned int r = overlap && overlap->probe_in_pd()[p] ? 1 : 0;
          probe_source.emplace_back(r, next[r]++);
        }
    }



    void
    Simulation::refuse_entries_of_other_models(
      dealii::ParameterHandler &prm) const
    {
      // The finite elements do not break.
      prm.enter_subsection("Damage");
      const std::string criteria =
        dealii::Utilities::trim(prm.get("Failure criteria"));
      prm.leave_subsection();
      if (model_name == "fem" && !criteria.empty())
        throw InputError("Damage/Failure criteria",
                         "the finite elements do not break (Simulation/Model "
                         "= fem); bonds break with Model = pd or coupled");
      // Tractions act on finite element faces only.
      if (model_name == "pd")
        {
          prm.enter_subsection("Finite elements");
          for (unsigned int c = 1; c <= FEM::FEParameters::max_tractions; ++c)
            {
              prm.enter_subsection("Traction " + std::to_string(c));
              const bool set =
                prm.get_integer("Boundary id") >= 0 ||
                prm.get("Region") != FEM::TractionCondition::default_region;
              prm.leave_subsection();
              if (set)
                {
                  prm.leave_subsection();
                  throw InputError(
                    "Finite elements/Traction " + std::to_string(c),
                    "tractions act on finite element faces; with "
                    "Simulation/Model = pd load the body through a "
                    "Boundary condition (velocity or displacement)");
                }
            }
          prm.leave_subsection();
        }
    }



    void
    Simulation::check_boundary_conditions(dealii::ParameterHandler &prm) const
    {
      // Each condition must act on some unknown of one of the regions.
      const auto &fe_bcs = fe->prescribed_motion();
      const auto &pd_bcs = pd->prescribed_motion();
      for (unsigned int c = 0; c < fe_bcs.size(); ++c)
        {
          const unsigned long n =
            dealii::Utilities::MPI::sum(static_cast<unsigned long>(
                                          fe_bcs[c].index.size() +
                                          pd_bcs[c].index.size()),
                                        comm);
          if (n == 0)
            {
              Geometry::BoundaryConditionParameters boundary;
              boundary.parse_parameters(prm, 1.);
              const auto &bc = boundary.conditions[c];
              throw InputError(bc.name + "/Region",
                               "'" + bc.region.description() +
                                 "' contains no node of the body");
            }
        }
    }



    std::string
    Simulation::size_summary() const
    {
      std::string summary;
      for (const auto *region : regions)
        summary += region->size_summary();
      if (overlap)
        summary += overlap->size_summary();
      return summary;
    }



    unsigned long
    Simulation::n_nodes()
    {
      unsigned long n = 0;
      for (auto *region : regions)
        n += region->state().n_nodes;
      return dealii::Utilities::MPI::sum(n, comm);
    }



    std::vector<std::string>
    Simulation::warnings() const
    {
      std::vector<std::string> all;
      for (const auto *region : regions)
        for (const std::string &w : region->warnings())
          if (std::find(all.begin(), all.end(), w) == all.end())
            all.push_back(w);
      if (overlap)
        {
          // A zone no wider than its overlaps: every node follows the
          // finite elements, and the peridynamics only costs.
          const unsigned long n_owned = pd->get_model().get_nodes().n_owned;
          const unsigned long n_all =
            dealii::Utilities::MPI::sum(n_owned, comm);
          const unsigned long n_free =
            dealii::Utilities::MPI::sum(n_owned - pd->slaved_nodes().size(),
                                        comm);
          if (n_free == 0)
            all.push_back("Coupling/PD zone: all " + std::to_string(n_all) +
                          " peridynamic nodes are slaved to the finite "
                          "elements (the zone is no wider than its "
                          "overlaps), so none moves by its own forces: "
                          "widen the zone or narrow Coupling/Overlap width");
        }
      return all;
    }



    void
    Simulation::open_output(const IO::OutputParameters &output,
                            const unsigned int          keep,
                            const IO::CheckpointRecord *resume_from)
    {
      std::vector<std::string> names;
      for (const auto *region : regions)
        names.push_back(region->name());
      checkpoint_root     = output.directory + "/checkpoints";
      checkpoints_to_keep = keep;
      restart             = resume_from ? *resume_from : IO::CheckpointRecord();
      // A restart continues the tables after the checkpoint's rows.
      std::uint64_t                        probes_at = 0, statistics_at = 0;
      std::unique_ptr<Base::ArchiveReader> run;
      if (resume_from)
        {
          const IO::CheckpointFile &f = restart.file("run.bin");
          run =
            std::make_unique<Base::ArchiveReader>(restart.folder + "/run.bin",
                                                  f.size,
                                                  f.hash);
          run->tag("loop");
          run->get<TimeIntegration::LoopState>();
          run->tag("tables");
          probes_at     = run->get<std::uint64_t>();
          statistics_at = run->get<std::uint64_t>();
        }
      std::string error;
      if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        try
          {
            probes.open(output.directory, probes_at);
            statistics.open(output.directory,
                            names,
                            overlap != nullptr,
                            statistics_at);
          }
        catch (const std::exception &e)
          {
            error = e.what();
          }
      error = dealii::Utilities::MPI::broadcast(comm, error, 0);
      if (!error.empty())
        throw std::runtime_error(error);
      milestones = IO::DamageMilestones();
      if (resume_from)
        milestones.replay(output.directory, statistics_at, comm);
      field_writers.clear();
      if (output.write_vtu || output.write_hdf5)
        for (const auto *region : regions)
          field_writers.push_back(
            std::make_unique<IO::FieldWriter>(output.directory,
                                              region->name() + "_fields",
                                              output.write_vtu,
                                              output.write_hdf5,
                                              comm));
      if (run)
        {
          run->tag("fields");
          const auto n = run->get<std::uint64_t>();
          if (n != field_writers.size())
            throw std::runtime_error(
              "the checkpoint's run wrote " + std::to_string(n) +
              " field series, this one writes " +
              std::to_string(field_writers.size()) +
              " (Output/Write VTU and Write HDF5 must stay as they were)");
          for (auto &writer : field_writers)
            writer->load_state(*run);
        }
      output_open = true;
    }



    IO::CheckpointRecord
    Simulation::find_restart(const std::string          &directory,
                             dealii::ConditionalOStream &pcout) const
    {
      // Rank 0 reads and checks the files; every process then reads its
      // part of the one it chose.
      std::string folder, error;
      if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        try
          {
            std::vector<std::string>   refused;
            const IO::CheckpointRecord r =
              IO::find_newest_checkpoint(directory, refused);
            for (const std::string &why : refused)
              pcout << "  warning: checkpoint refused: " << why << "\n";
            folder = r.folder;
            const IO::ParameterDifference d =
              IO::first_physics_difference(r.parameters, parameters_text);
            if (!d.path.empty())
              error = "parameter '" + d.path + "': is '" + d.here +
                      "' here but '" + d.checkpoint + "' in the checkpoint " +
                      r.folder +
                      "; a restart keeps every parameter but those of Output "
                      "and Simulation/End time";
            else if (!mesh_digest_of(r.parameters).empty() &&
                     mesh_digest_of(r.parameters) !=
                       mesh_digest_of(parameters_text))
              error = "parameter 'Geometry/Mesh file': the file's content "
                      "has changed since the checkpoint " +
                      r.folder +
                      " was written; a restart needs the mesh it was "
                      "written with";
          }
        catch (const std::exception &e)
          {
            error = e.what();
          }
      error = dealii::Utilities::MPI::broadcast(comm, error, 0);
      if (!error.empty())
        throw std::runtime_error(error);
      folder = dealii::Utilities::MPI::broadcast(comm, folder, 0);
      // The files were checked on rank 0; the record is read everywhere.
      IO::CheckpointRecord record;
      Base::collectively(comm, [&]() {
        record = IO::read_checkpoint_record(folder);
      });
      return record;
    }



    void
    Simulation::write_checkpoint(const TimeIntegration::LoopState &state)
    {
      dealii::TimerOutput::Scope scope(timer, "checkpoint");
      const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
      const unsigned int n_processes =
        dealii::Utilities::MPI::n_mpi_processes(comm);
      IO::CheckpointRecord record;
      record.folder      = IO::checkpoint_folder(checkpoint_root, state.step);
      record.step        = state.step;
      record.time        = state.time;
      record.n_processes = n_processes;
      record.parameters  = parameters_text;
      // Each step's failure (a full disk on one process) reaches every
      // process: none is left waiting for one that failed.
      Base::collectively(comm, [&]() {
        if (rank == 0)
          {
            // A folder of this step is a left-over of an interrupted run.
            std::filesystem::remove_all(record.folder);
            std::filesystem::create_directories(record.folder);
          }
      });

      std::vector<IO::CheckpointFile> files;
      Base::collectively(comm, [&]() {
        for (const auto *region : regions)
          {
            const std::string name = region->name() + "_" +
                                     dealii::Utilities::int_to_string(rank, 4) +
                                     ".bin";
            Base::ArchiveWriter out(record.folder + "/" + name);
            region->save_state(out);
            const auto [size, hash] = out.close();
            files.push_back({name, size, hash});
          }
      });
      Base::collectively(comm, [&]() {
        if (rank != 0)
          return;
        {
          Base::ArchiveWriter out(record.folder + "/run.bin");
          out.tag("loop");
          out.write(state);
          out.tag("tables");
          out.write<std::uint64_t>(probes.size());
          out.write<std::uint64_t>(statistics.size());
          out.tag("fields");
          out.write<std::uint64_t>(field_writers.size());
          for (const auto &writer : field_writers)
            writer->save_state(out);
          const auto [size, hash] = out.close();
          files.push_back({"run.bin", size, hash});
        }
      });
      // Gathering the files' records waits for every process's files.
      std::ostringstream listing;
      for (const auto &f : files)
        listing << f.name << ' ' << f.size << ' ' << f.hash << '\n';
      for (const std::string &part :
           dealii::Utilities::MPI::gather(comm, listing.str(), 0))
        {
          std::istringstream in(part);
          IO::CheckpointFile f;
          while (in >> f.name >> f.size >> f.hash)
            record.files.push_back(f);
        }
      Base::collectively(comm, [&]() {
        if (rank != 0)
          return;
        {
          IO::write_checkpoint_record(record);
          IO::prune_checkpoints(checkpoint_root, checkpoints_to_keep);
          std::uint64_t bytes = 0;
          for (const auto &f : record.files)
            bytes += f.size;
          std::cout << "checkpoint at step " << state.step
                    << ", t = " << state.time << " s: " << record.folder << " ("
                    << std::setprecision(3) << bytes / 1e6
                    << std::setprecision(6) << " MB)" << std::endl;
        }
      });
    }



    bool
    Simulation::restore_checkpoint(TimeIntegration::LoopState &state)
    {
      if (restart.folder.empty())
        return false;
      {
        const IO::CheckpointFile &f = restart.file("run.bin");
        Base::ArchiveReader run(restart.folder + "/run.bin", f.size, f.hash);
        run.tag("loop");
        run.read(state);
      }
      const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
      const bool         same =
        restart.n_processes == dealii::Utilities::MPI::n_mpi_processes(comm);
      for (auto *region : regions)
        {
          TimeIntegration::CheckpointSource source;
          source.n_writers                 = restart.n_processes;
          source.same_partition_writer     = same ? static_cast<int>(rank) : -1;
          const std::string           name = region->name();
          const IO::CheckpointRecord &record = restart;
          source.open = [&record, name](const unsigned int w) {
            const std::string file =
              name + "_" + dealii::Utilities::int_to_string(w, 4) + ".bin";
            const IO::CheckpointFile &f = record.file(file);
            return Base::ArchiveReader(record.folder + "/" + file,
                                       f.size,
                                       f.hash);
          };
          region->load_state(source);
        }
      return true;
    }



    IO::StatisticsRow
    Simulation::statistics_row(const unsigned int step,
                               const double       time,
                               const double       dt,
                               const double       wall_time)
    {
      IO::StatisticsRow row;
      row.step      = step;
      row.time      = time;
      row.time_step = dt;
      row.wall_time = wall_time;
      for (auto *region : regions)
        {
          IO::RegionEnergies energies;
          energies.kinetic_energy = integrator->kinetic_energy(*region, dt);
          energies.strain_energy  = region->strain_energy();
          row.kinetic_energy += energies.kinetic_energy;
          row.strain_energy += energies.strain_energy;
          row.external_work += integrator->external_work(*region);
          row.max_velocity =
            std::max(row.max_velocity,
                     dealii::Utilities::MPI::max(
                       TimeIntegration::max_finite_speed(region->state()),
                       comm));
          const TimeIntegration::DamageStatistics damage =
            region->damage_statistics();
          row.broken_bonds += damage.broken_bonds;
          row.damaged_nodes += damage.damaged_nodes;
          row.fragments += damage.fragments;
          row.overlap_critical_bonds += damage.overlap_critical_bonds;
          row.regions.push_back(energies);
        }
      return row;
    }



    void
    Simulation::write_output(const unsigned int step,
                             const double       time,
                             const double       dt,
                             const double       wall_time,
                             const bool         fields)
    {
      if (!output_open)
        return;
      dealii::TimerOutput::Scope scope(timer, "output");
      std::vector<std::vector<TimeIntegration::ProbeSample>> by_region;
      for (const auto *region : regions)
        by_region.push_back(region->probe_samples());
      std::vector<TimeIntegration::ProbeSample> samples;
      for (const auto &[r, k] : probe_source)
        samples.push_back(by_region[r][k]);
      const IO::StatisticsRow row = statistics_row(step, time, dt, wall_time);
      last_row                    = row;
      milestones.observe(row);
      if (fields)
        for (unsigned int r = 0; r < field_writers.size(); ++r)
          {
            field_frames.resize(field_writers.size());
            regions[r]->field_frame(field_frames[r]);
            field_writers[r]->write(field_frames[r], time);
          }
      // Rank 0 writes the tables; a failure there (a full disk) reaches
      // every process, none is left waiting at the next collective call.
      Base::collectively(comm, [&]() {
        if (dealii::Utilities::MPI::this_mpi_process(comm) != 0)
          return;
        for (unsigned int p = 0; p < samples.size(); ++p)
          probes.write(time, p, samples[p]);
        statistics.write(row);
        probes.flush();
        statistics.flush();
      });
    }
  } // namespace App
} // namespace perideal
