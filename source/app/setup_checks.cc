#include <perideal/app/memory_estimate.h>
#include <perideal/app/setup_checks.h>
#include <perideal/base/input_error.h>
#include <perideal/fem/fe_parameters.h>
#include <perideal/geometry/boundary_conditions.h>
#include <perideal/geometry/scene.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/time_integration/stability.h>
#include <perideal/time_integration/time_loop.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

namespace perideal
{
  namespace App
  {
    namespace
    {
      /**
       * Why @p directory could not be created, or "" if it could: the
       * deepest part of the path that exists must be a directory that may
       * be written. Nothing is created (only a fully checked input gets an
       * output directory).
       */
      std::string
      directory_problem(const std::string &directory)
      {
        namespace fs = std::filesystem;
        std::error_code ec;
        fs::path        path = fs::absolute(directory, ec);
        if (ec)
          return "cannot resolve '" + directory + "': " + ec.message();
        while (!fs::exists(path, ec) && path.has_relative_path())
          path = path.parent_path();
        if (!fs::is_directory(path, ec))
          return "cannot create '" + directory + "': '" + path.string() +
                 "' is not a directory";
        if (access(path.c_str(), W_OK | X_OK) != 0)
          return "cannot create '" + directory + "': '" + path.string() +
                 "' is not writable";
        const fs::path checkpoints = fs::path(directory) / "checkpoints";
        if (fs::exists(checkpoints, ec) && !fs::is_directory(checkpoints, ec))
          return "'" + checkpoints.string() +
                 "' is not a directory: PeriDeal keeps its checkpoints "
                 "there (remove it or choose another Output/Directory)";
        return "";
      }
    } // namespace



    void
    check_scene_at_setup(dealii::ParameterHandler &prm,
                         const MPI_Comm            comm,
                         std::ostream             &out)
    {
      check_memory(prm, comm, out);

      prm.enter_subsection("Simulation");
      const std::string model = prm.get("Model");
      prm.leave_subsection();
      Geometry::Scene scene;
      scene.parse_parameters(prm);
      const Geometry::Scene::Extent extent = scene.extent();
      Materials::MaterialParameters material;
      material.parse_parameters(prm);
      TimeIntegration::TimeLoopParameters loop;
      loop.parse_parameters(prm);

      Geometry::ValueBounds bounds;
      // The speed at which a running scene stops as a runaway: an input
      // beyond it could only stop at its first step.
      bounds.speed =
        TimeIntegration::runaway_speed(material.dilatational_wave_speed());
      bounds.displacement =
        100 * extent.box.get_boundary_points().first.distance(
                extent.box.get_boundary_points().second);
      bounds.acceleration = bounds.speed / loop.end_time;
      bounds.traction     = 100 * material.youngs_modulus;
      bounds.end_time     = loop.end_time;
      bounds.box          = extent.box;
      bounds.is_box       = scene.is_box();

      Geometry::InitialConditionParameters initial;
      initial.parse_parameters(prm);
      initial.check_values(extent.points, bounds);

      // The regions' default tolerance: half the node spacing (of the
      // lattice, or of the finite element support points).
      FEM::FEParameters fe;
      double            spacing = std::cbrt(extent.cell_volume);
      if (model == "fem")
        {
          fe.parse_parameters(prm);
          spacing /= fe.degree;
        }
      Geometry::BoundaryConditionParameters boundary;
      boundary.parse_parameters(prm, spacing);
      boundary.check_values(extent.points, bounds);
      if (model != "pd")
        {
          fe.parse_parameters(prm);
          fe.parse_tractions(prm, 0.5 * spacing);
          fe.check_traction_values(extent.points, bounds);
        }
    }



    void
    check_output_directory(const std::string &directory, const MPI_Comm comm)
    {
      // Rank 0 creates the directory after the set-up: it checks here and
      // tells the others, so that all stop alike.
      const std::string problem = dealii::Utilities::MPI::broadcast(
        comm,
        dealii::Utilities::MPI::this_mpi_process(comm) == 0 ?
          directory_problem(directory) :
          std::string(),
        0);
      if (!problem.empty())
        throw InputError("Output/Directory", problem);
    }
  } // namespace App
} // namespace perideal
