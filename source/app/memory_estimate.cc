#include <perideal/app/memory_estimate.h>
#include <perideal/base/input_error.h>
#include <perideal/coupling/coupling_parameters.h>
#include <perideal/fem/fe_parameters.h>
#include <perideal/geometry/scene.h>
#include <perideal/pd/influence_function.h>
#include <perideal/pd/pd_parameters.h>

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

namespace perideal
{
  namespace App
  {
    namespace
    {
      /*
       * Bytes per item. A bond holds its neighbour (4 B) and its status
       * (1 B), and its weight (8 B) only with an influence function that
       * is not constant; a node's own arrays (positions, velocities, force,
       * stress, deformation gradient, rotation, shape tensor, plastic
       * strain, ghost copies) come to at most about 900 B. With 116 bonds
       * per node these bound the measured 11.6 B per directed bond of PD
       * data of the notched bar at 1.07 M nodes (doc/performance.md,
       * "Memory") from above.
       */
      constexpr double bytes_per_bond        = 5;
      constexpr double bytes_per_bond_weight = 8;
      constexpr double bytes_per_node        = 900;
      /** A mesh cell on every process where the mesh path builds the
       * whole body's mesh and node list (mesh files, refined or coupled
       * scenes): deal.II's serial Triangulation and the node list. */
      constexpr double bytes_per_replicated_cell = 1200;
      /** Finite elements, a distributed cell (mesh, DoF handler, stored
       * shape gradients of the cell loop) and a DoF (a dozen vectors). */
      constexpr double bytes_per_fe_cell = 3000;
      constexpr double bytes_per_fe_dof  = 150;
      /** MPI runtime, libraries, buffers of one process. */
      constexpr double bytes_per_process = 150e6;
      /** The largest process of several holds its share and a ghost
       * layer (measured: 53.4% of the whole on 2 processes). */
      constexpr double share_overhead = 1.07;

      /** The volume of @p box widened by @p margin and clipped to @p body,
       * as a fraction of @p body's. */
      double
      fraction_within(const dealii::BoundingBox<3> &box,
                      const double                  margin,
                      const dealii::BoundingBox<3> &body)
      {
        double fraction = 1;
        for (unsigned int d = 0; d < 3; ++d)
          {
            const double lo =
              std::max(box.lower_bound(d) - margin, body.lower_bound(d));
            const double hi =
              std::min(box.upper_bound(d) + margin, body.upper_bound(d));
            fraction *= std::max(0., hi - lo) / body.side_length(d);
          }
        return fraction;
      }

      /** The first number of a line "Name:   123 kB" in @p file, in
       * bytes, or -1. */
      double
      read_kb_entry(const std::string &file, const std::string &name)
      {
        std::ifstream in(file);
        std::string   line;
        while (std::getline(in, line))
          if (line.compare(0, name.size(), name) == 0)
            {
              std::istringstream value(line.substr(name.size()));
              double             kb;
              if (value >> kb)
                return kb * 1024;
            }
        return -1;
      }

      /** A number alone in @p file ("max" or missing: -1). */
      double
      read_number(const std::string &file)
      {
        std::ifstream in(file);
        double        x;
        if (in >> x)
          return x;
        return -1;
      }
    } // namespace



    std::string
    format_bytes(const double bytes)
    {
      const char        *units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
      double             x       = bytes;
      unsigned int       u       = 0;
      std::ostringstream out;
      while (x >= 999.5 && u < 6)
        {
          x /= 1000;
          ++u;
        }
      out << std::fixed << std::setprecision(x < 9.95 && u > 0 ? 1 : 0) << x
          << " " << units[u];
      return out.str();
    }



    namespace
    {
      /** A count estimated as a double: a whole number, or in scientific
       * notation if large. */
      std::string
      count(const double n)
      {
        std::ostringstream out;
        if (n < 1e12)
          out << static_cast<unsigned long long>(std::llround(n));
        else
          out << std::setprecision(3) << n;
        return out.str();
      }
    } // namespace



    std::string
    MemoryEstimate::summary() const
    {
      std::ostringstream out;
      out << format_bytes(bytes) << " (";
      if (pd_nodes > 0)
        out << count(pd_nodes) << " nodes, ~" << std::setprecision(2) << bonds
            << " bonds" << (fe_dofs > 0 ? ", " : "");
      if (fe_dofs > 0)
        out << count(fe_dofs) << " FE DoFs";
      out << ")";
      return out.str();
    }



    MemoryEstimate
    estimate_memory(dealii::ParameterHandler &prm,
                    const unsigned int        n_processes)
    {
      prm.enter_subsection("Simulation");
      const std::string model = prm.get("Model");
      prm.leave_subsection();
      Geometry::Scene scene;
      scene.parse_parameters(prm);
      const Geometry::Scene::Extent extent  = scene.extent();
      const double                  spacing = std::cbrt(extent.cell_volume);
      // The mesh path (every process builds the whole body's mesh and
      // node list) serves all but an unrefined box of peridynamics alone.
      const bool replicated =
        model != "pd" || !scene.is_box() || scene.get_global_refinements() > 0;
      MemoryEstimate e;
      double         bond_bytes       = bytes_per_bond;
      double         replicated_bytes = 0;
      double         fe_coarse_cells  = 0;

      if (model != "fem")
        {
          PD::PDParameters pd;
          pd.parse_parameters(prm);
          const double horizon = pd.horizon_for_spacing(spacing);
          e.pd_nodes           = extent.n_cells;
          if (!PD::InfluenceFunction(pd.influence_function, horizon)
                 .is_constant())
            bond_bytes += bytes_per_bond_weight;
          if (model == "coupled")
            {
              // Nodes in the PD zone, the overlap and the ghost layer.
              Coupling::CouplingParameters coupling;
              coupling.parse_parameters(prm, scene, horizon);
              const double band = (coupling.overlap_horizons + 2) * horizon;
              double       f    = 0;
              for (const auto &zone : coupling.pd_zone)
                f += fraction_within(zone, band, extent.box);
              e.pd_nodes = std::min(1., f) * extent.n_cells;

              // Coarse FE cells, refined as the lattice is (Global
              // refinements); those in the zone removed, those within the
              // band (and a cell) of it refined towards it.
              fe_coarse_cells = 1;
              for (const unsigned int n : coupling.fe_subdivisions)
                fe_coarse_cells *= n;
              const double global =
                std::pow(2., scene.get_global_refinements());
              const double cell = extent.box.side_length(0) /
                                  (global * coupling.fe_subdivisions[0]);
              double zone_fraction = 0, near = 0;
              for (const auto &zone : coupling.pd_zone)
                {
                  zone_fraction += fraction_within(zone, 0, extent.box);
                  near += fraction_within(zone, band + cell, extent.box);
                }
              zone_fraction = std::min(1., zone_fraction);
              near          = std::max(0., std::min(1., near) - zone_fraction);
              e.fe_cells    = fe_coarse_cells * std::pow(global, 3) *
                           (1 - zone_fraction +
                            near * (std::pow(8., coupling.fe_refinements) - 1));
            }
          // A full family: the lattice points within the horizon.
          const double family =
            4. / 3. * M_PI * std::pow(horizon, 3) / extent.cell_volume;
          e.bonds = e.pd_nodes * std::min(std::max(0., e.pd_nodes - 1), family);
          if (replicated)
            replicated_bytes += bytes_per_replicated_cell * extent.n_cells;
        }
      if (model == "fem")
        {
          e.fe_cells = extent.n_cells;
          fe_coarse_cells =
            extent.n_cells / std::pow(8., scene.get_global_refinements());
        }
      if (model != "pd")
        {
          FEM::FEParameters fe;
          fe.parse_parameters(prm);
          const double p = fe.degree;
          // Support points: p^3 per cell, plus the faces on the surface.
          e.fe_dofs =
            3 * (p == 1 && model == "fem" ?
                   extent.n_vertices :
                   e.fe_cells * p * p * p * (1 + 3 / std::cbrt(e.fe_cells)));
          // p4est keeps the coarse mesh on every process.
          replicated_bytes += bytes_per_replicated_cell * fe_coarse_cells;
        }

      const double shared = bond_bytes * e.bonds + bytes_per_node * e.pd_nodes +
                            bytes_per_fe_cell * e.fe_cells +
                            bytes_per_fe_dof * e.fe_dofs;
      const double share = n_processes > 1 ? share_overhead / n_processes : 1;
      e.bytes_per_process =
        bytes_per_process + replicated_bytes + shared * share;
      e.bytes = n_processes * (bytes_per_process + replicated_bytes) +
                shared * (n_processes > 1 ? share_overhead : 1);
      e.bonds_per_process = e.bonds * share;
      return e;
    }



    double
    available_memory(const unsigned int processes_on_machine)
    {
      double       available = std::numeric_limits<double>::infinity();
      const double n         = std::max(1u, processes_on_machine);
      const double meminfo   = read_kb_entry("/proc/meminfo", "MemAvailable:");
      if (meminfo >= 0)
        available = std::min(available, meminfo / n);
      // cgroup v2, then v1 (an unlimited v1 group reports a huge number).
      double limit = read_number("/sys/fs/cgroup/memory.max");
      double usage = read_number("/sys/fs/cgroup/memory.current");
      if (limit < 0)
        {
          limit = read_number("/sys/fs/cgroup/memory/memory.limit_in_bytes");
          usage = read_number("/sys/fs/cgroup/memory/memory.usage_in_bytes");
        }
      if (limit > 0 && limit < 1e18)
        available = std::min(available, std::max(0., limit - usage) / n);
      // Per-process limits (ulimit -v, -d): a bad_alloc, not the OOM killer.
      rlimit r;
      if (getrlimit(RLIMIT_AS, &r) == 0 && r.rlim_cur != RLIM_INFINITY)
        available =
          std::min(available,
                   std::max(0.,
                            static_cast<double>(r.rlim_cur) -
                              read_kb_entry("/proc/self/status", "VmSize:")));
      if (getrlimit(RLIMIT_DATA, &r) == 0 && r.rlim_cur != RLIM_INFINITY)
        available =
          std::min(available,
                   std::max(0.,
                            static_cast<double>(r.rlim_cur) -
                              read_kb_entry("/proc/self/status", "VmData:")));
      return available;
    }



    void
    check_memory(dealii::ParameterHandler &prm,
                 const MPI_Comm            comm,
                 std::ostream             &out)
    {
      const unsigned int n_processes =
        dealii::Utilities::MPI::n_mpi_processes(comm);
      const MemoryEstimate e = estimate_memory(prm, n_processes);
      if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
        out << "  memory estimate        " << e.summary() << std::endl;

      // The processes on this machine share its memory.
      MPI_Comm machine;
      MPI_Comm_split_type(
        comm, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &machine);
      const unsigned int on_machine =
        dealii::Utilities::MPI::n_mpi_processes(machine);
      MPI_Comm_free(&machine);
      // Every process decides on the same numbers, so all throw alike.
      const double available =
        dealii::Utilities::MPI::min(available_memory(on_machine), comm);

      // In a coupling whose refined finite elements hold most of the
      // estimate, their refinements are the entry to change (the bytes per
      // DoF and cell of estimate_memory()).
      prm.enter_subsection("Simulation");
      const bool coupled = prm.get("Model") == "coupled";
      prm.leave_subsection();
      prm.enter_subsection("Coupling");
      const bool fe_refined = prm.get_integer("FE refinements") > 0;
      prm.leave_subsection();
      const bool fe_refinements =
        coupled && fe_refined &&
        bytes_per_fe_dof * e.fe_dofs + bytes_per_fe_cell * e.fe_cells >
          0.5 * e.bytes;
      const std::string parameter =
        fe_refinements ? "Coupling/FE refinements" : "Geometry/Subdivisions";
      const std::string hint =
        fe_refinements ?
          "; use fewer Coupling/FE refinements, fewer Geometry/Subdivisions "
          "or more machines" :
          "; use fewer Geometry/Subdivisions or Global refinements, a "
          "smaller horizon, or more machines";
      std::ostringstream msg;
      msg << "the scene needs an estimated " << e.summary();
      if (n_processes > 1)
        msg << ", " << format_bytes(e.bytes_per_process) << " per process on "
            << n_processes << " processes";
      // Memory first: it is the limit a too large scene meets on any
      // machine; the index limits matter only on very large ones.
      if (e.bytes_per_process > available)
        throw InputError(parameter,
                         msg.str() + ": more than the " +
                           format_bytes(available) +
                           " available to a process here (MemAvailable, "
                           "cgroup and ulimit limits, shared by the "
                           "processes of a machine)" +
                           hint);
      if (e.pd_nodes >= std::numeric_limits<unsigned int>::max())
        throw InputError("Geometry/Subdivisions",
                         msg.str() +
                           ": more peridynamic nodes than an unsigned int "
                           "counts (4294967295)" +
                           hint);
      if (e.bonds_per_process >= std::numeric_limits<unsigned int>::max())
        throw InputError("Geometry/Subdivisions",
                         msg.str() +
                           ": more bonds on a process than an unsigned int "
                           "counts (4294967295)" +
                           hint);
    }
  } // namespace App
} // namespace perideal
