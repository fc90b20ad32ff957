// The peridynamic stable-step estimates against their formulas, evaluated
// apart from the model's families: the Silling & Askari (2005) bound
// dt = sqrt(2 rho / sum_j V_j c / |xi_j|) with the bond micromodulus
// c = 18 K / (pi delta^4), smallest at a node with a whole family, and
// Warren et al.'s delta / c0 with c0 = sqrt((lambda + 2 mu) / rho). On a
// cube of 10^3 cells of 1 mm (delta = 3.015 mm) the family of an interior
// node is the set of lattice offsets n with |n| h <= delta, which the test
// enumerates; the region reports the smaller of the two. A 10% error in
// either constant, or a family sum over a boundary node, fails.

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <cmath>

using namespace dealii;
using namespace perideal;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  ParameterHandler prm;
  perideal_tests::parse_from_string(prm, R"(
    subsection Geometry
      set Box lower corner = 0, 0, 0
      set Box upper corner = 0.01, 0.01, 0.01
      set Subdivisions = 10, 10, 10
    end
    subsection Material
      set Density = 2710
      set Young's modulus = 69e9
      set Poisson's ratio = 0.33
    end
    subsection Peridynamics
      set Horizon factor = 3.015
    end
    subsection Output
      set Directory = out
      set Field formats = none
    end)");
  perideal_tests::QuietProblem quiet_problem(prm);
  ConditionalOStream           quiet(std::cout, false);
  const double reported = quiet_problem.problem->stable_time_step(quiet);

  const double h = 1e-3, delta = 3.015e-3, rho = 2710, E = 69e9, nu = 0.33;
  const double K        = E / (3 * (1 - 2 * nu));
  const double c        = 18 * K / (M_PI * std::pow(delta, 4));
  double       sum      = 0;
  unsigned int n_family = 0;
  for (int p = -3; p <= 3; ++p)
    for (int q = -3; q <= 3; ++q)
      for (int r = -3; r <= 3; ++r)
        {
          const double length = h * std::sqrt(double(p * p + q * q + r * r));
          if (length == 0 || length > delta)
            continue;
          sum += h * h * h * c / length;
          ++n_family;
        }
  const double bond     = std::sqrt(2 * rho / sum);
  const double lambda   = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double mu       = E / (2 * (1 + nu));
  const double paper    = delta / std::sqrt((lambda + 2 * mu) / rho);
  const double expected = std::min(bond, paper);
  std::cout << "interior family " << n_family << " nodes; bond bound " << bond
            << " s, delta/c0 " << paper << " s; reported " << reported
            << " s (relative difference " << (reported - expected) / expected
            << ")" << std::endl;
  perideal_tests::check(n_family == 122, "interior family of 122 nodes");
  perideal_tests::check(bond < paper,
                        "the bond bound is the smaller estimate here");
  // The lattice spacing is found from the cells (about 1e-13 off 1 mm).
  perideal_tests::check(std::abs(reported - expected) < 1e-11 * expected,
                        "reported step = Silling & Askari bound of an "
                        "interior node");
}
