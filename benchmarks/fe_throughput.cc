// Throughput of the finite element internal force: deal.II's matrix-free
// evaluation (FEM::MatrixFreeInternalForce) and the cell loop
// (FEM::InternalForce; shared element stiffness matrices for the linear
// law), Q1 and Q2, linear and St. Venant-Kirchhoff, with 1 and 2 threads,
// and the largest difference of the two forces relative to the largest
// force. The mesh is a 0.1 m cube
// refined once globally and once more in a ball (hanging nodes), about
// 0.6 M dofs for either degree (Q1 on 56^3 cells, Q2 on 28^3). Prints
// DoF-evaluations per second: global dofs times evaluations over wall
// seconds, for all processes together. The matrix-free figure is that of
// the FE region's call (vectors of the locally relevant layout, copied into
// MatrixFree's); "in place" is with vectors of MatrixFree's own layout.
// Writes no files.
// Usage: [mpirun -np P] fe_throughput [evaluations] [Q1 cells per edge]

#include <perideal/fem/internal_force.h>
#include <perideal/fem/matrix_free_force.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>

#include <algorithm>
#include <cmath>
#include <iostream>

using namespace dealii;
using namespace perideal;

namespace
{
  /** Wall seconds of @p n calls of @p f, the slowest process. */
  template <typename F>
  double
  time_calls(const unsigned int n, const F &f)
  {
    f(); // warm-up (first-touch of the work arrays, ghost maps)
    MPI_Barrier(MPI_COMM_WORLD);
    Timer clock;
    for (unsigned int k = 0; k < n; ++k)
      f();
    MPI_Barrier(MPI_COMM_WORLD);
    return Utilities::MPI::max(clock.wall_time(), MPI_COMM_WORLD);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 2);
  const unsigned int n_evaluations = argc > 1 ? std::stoi(argv[1]) : 20;
  const unsigned int q1_cells      = argc > 2 ? std::stoi(argv[2]) : 56;
  ConditionalOStream out(std::cout,
                         Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0);
  const unsigned int n_ranks = Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
  const double       E = 69e9, nu = 0.33;
  const double       lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double       mu     = E / (2 * (1 + nu));
  out << "matrix-free cells per batch (VectorizedArray lanes): "
      << FEM::MatrixFreeInternalForce::n_lanes() << ", processes " << n_ranks
      << std::endl;

  for (const unsigned int p : {1u, 2u})
    {
      parallel::distributed::Triangulation<3> tria(MPI_COMM_WORLD);
      const unsigned int                      coarse = q1_cells / (2 * p);
      GridGenerator::subdivided_hyper_rectangle(tria,
                                                {coarse, coarse, coarse},
                                                Point<3>(),
                                                Point<3>(0.1, 0.1, 0.1));
      tria.refine_global(1);
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->is_locally_owned() &&
            cell->center().distance(Point<3>(0.03, 0.03, 0.03)) < 0.012)
          cell->set_refine_flag();
      tria.execute_coarsening_and_refinement();
      const FESystem<3> fe(FE_Q<3>(QGaussLobatto<1>(p + 1)), 3);
      DoFHandler<3>     dof_handler(tria);
      dof_handler.distribute_dofs(fe);
      const MappingQ<3> mapping(1);
      IndexSet          relevant;
      DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
      AffineConstraints<double> constraints(relevant);
      DoFTools::make_hanging_node_constraints(dof_handler, constraints);
      constraints.close();
      const double n_dofs = dof_handler.n_dofs();
      out << "Q" << p << ": " << tria.n_global_active_cells() << " cells, "
          << dof_handler.n_dofs() << " dofs, " << n_evaluations
          << " evaluations of each kernel" << std::endl;

      // A pseudo-random displacement (the cost does not depend on it),
      // constrained, with ghosts.
      FEM::VectorType u(dof_handler.locally_owned_dofs(),
                        relevant,
                        MPI_COMM_WORLD);
      for (unsigned int i = 0; i < u.locally_owned_size(); ++i)
        u.local_element(i) =
          1e-4 * std::sin(0.37 * u.get_partitioner()->local_to_global(i));
      constraints.distribute(u);
      u.update_ghost_values();
      FEM::VectorType f(u);

      for (const unsigned int n_threads : {1u, 2u})
        {
          MultithreadInfo::set_thread_limit(n_threads);
          for (const auto law : {FEM::FEParameters::Law::linear_elastic,
                                 FEM::FEParameters::Law::st_venant_kirchhoff})
            {
              const FEM::ElasticLaw              elastic(law, lambda, mu);
              Timer                              setup;
              const FEM::MatrixFreeInternalForce matrix_free(mapping,
                                                             dof_handler,
                                                             constraints,
                                                             elastic);
              const double                       setup_mf = setup.wall_time();
              FEM::VectorType                    u_mf, f_mf;
              matrix_free.initialize_dof_vector(u_mf);
              matrix_free.initialize_dof_vector(f_mf);
              for (unsigned int i = 0; i < u.locally_owned_size(); ++i)
                u_mf.local_element(i) = u.local_element(i);
              u_mf.update_ghost_values();
              const double t_mf       = time_calls(n_evaluations, [&]() {
                matrix_free.compute(u, u, f);
              });
              const double t_in_place = time_calls(n_evaluations, [&]() {
                matrix_free.compute(u_mf, u_mf, f_mf);
              });

              setup.restart();
              const FEM::InternalForce cell_loop(mapping,
                                                 dof_handler,
                                                 constraints,
                                                 elastic);
              const double             setup_loop = setup.wall_time();
              FEM::VectorType          f_loop(f);
              const double t_loop  = time_calls(n_evaluations, [&]() {
                cell_loop.compute(u, u, f_loop);
              });
              double       largest = 0, difference = 0;
              for (unsigned int i = 0; i < f.locally_owned_size(); ++i)
                {
                  largest    = std::max(largest, std::abs(f.local_element(i)));
                  difference = std::max(difference,
                                        std::abs(f.local_element(i) -
                                                 f_loop.local_element(i)));
                }
              largest    = Utilities::MPI::max(largest, MPI_COMM_WORLD);
              difference = Utilities::MPI::max(difference, MPI_COMM_WORLD);

              out << "  " << n_ranks << " x " << n_threads << " threads, "
                  << (law == FEM::FEParameters::Law::linear_elastic ? "linear" :
                                                                      "SVK   ")
                  << ": matrix-free " << n_dofs * n_evaluations / t_mf / 1e6
                  << " M/s (in place "
                  << n_dofs * n_evaluations / t_in_place / 1e6
                  << " M/s), cell loop "
                  << n_dofs * n_evaluations / t_loop / 1e6
                  << " M/s DoF-evaluations; difference " << difference / largest
                  << "; set-up " << setup_mf << " s / " << setup_loop << " s"
                  << std::endl;
            }
        }
    }
}
