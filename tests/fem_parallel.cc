// Results independent of the number of MPI ranks: the velocity-gradient
// bar (Q2, 40 x 2 x 2 cells, a refined band with hanging nodes across the
// partition boundary) run for 100 steps on all ranks and, on rank 0
// alone, on MPI_COMM_SELF. The probes (displacement, velocity, stress)
// must agree to 1e-10 relative to each quantity's largest magnitude: the
// only difference is the order of floating-point summation at shared
// nodes (round-off, ~1e-15).
#include "fem_bar_common.h"
#include "tests.h"

using namespace perideal_tests;

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool                               root =
    dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  if (root)
    initlog();
  const std::string text =
    "subsection Simulation\n set Model = fem\n set Time step = 5e-8\nend\n"
    "subsection Geometry\n set Box lower corner = 0, -6.415e-3, -6.415e-3\n"
    " set Box upper corner = 0.254, 6.415e-3, 6.415e-3\n"
    " set Subdivisions = 40, 2, 2\nend\n"
    "subsection Material\n set Density = 2710\n set Young's modulus = 69e9\n"
    " set Poisson's ratio = 0.33\nend\n"
    "subsection Finite elements\n set Polynomial degree = 2\n"
    " set Refinement boxes = 0.1,-1,-1,0.16,1,1\n set Box refinements = 1\n"
    "end\n"
    "subsection Initial conditions\n set Velocity = 394*x; -130*y; -130*z\n"
    "end\n"
    "subsection Boundary condition 1\n set Type = displacement\n"
    " set Boundary id = 0\nend\n"
    "subsection Probes\n set Points = 0.051,0,0; 0.127,0,0; 0.254,0,0; "
    "0.13,0.003,-0.002\nend\n"
    "subsection Output\n set Field formats = none\n";

  dealii::ParameterHandler prm;
  read_parameters(prm, text + " set Directory = parallel_output\nend\n");
  const History distributed = run_problem(prm, MPI_COMM_WORLD, 100);

  if (root)
    {
      dealii::ParameterHandler serial_prm;
      read_parameters(serial_prm,
                      text + " set Directory = serial_output\nend\n");
      const History serial = run_problem(serial_prm, MPI_COMM_SELF, 100);
      double        worst  = 0;
      for (unsigned int p = 0; p < serial[0].size(); ++p)
        {
          double du = 0, dv = 0, ds = 0, mu = 0, mv = 0, ms = 0;
          for (unsigned int n = 0; n < serial.size(); ++n)
            {
              const auto &a = serial[n][p], &b = distributed[n][p];
              du = std::max(du, (a.displacement - b.displacement).norm());
              dv = std::max(dv, (a.velocity - b.velocity).norm());
              ds = std::max(ds, (a.stress - b.stress).norm());
              mu = std::max(mu, a.displacement.norm());
              mv = std::max(mv, a.velocity.norm());
              ms = std::max(ms, a.stress.norm());
            }
          std::cout << "probe " << p << ": relative differences u " << du / mu
                    << ", v " << dv / mv << ", stress " << ds / ms << std::endl;
          worst = std::max({worst, du / mu, dv / mv, ds / ms});
        }
      check(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) == 2,
            "two ranks");
      check(worst < 1e-10, "probes equal to 1e-10 on 1 and 2 ranks");
    }
  return 0;
}
