// Node damage phi_i = 1 - sum_j mu w V_j / sum_j w V_j (DESIGN.md, the
// paper's eq. 29 with the influence function w), checked against the
// definition evaluated from the node positions alone: on a box lattice of
// 12 x 6 x 6 cells every bond across x = 0 is broken, and every bond across
// y = 0 among the nodes with x > 0. The families and weights the test sums
// come from a search over all node pairs (|xi| <= delta) with the lattice's
// cell volume, not from the model's families. A node is damaged where its
// expected damage is positive. Both for the constant influence function
// (the paper's; the damage is then a volume fraction) and the Gaussian one.
// A damage 10% off the fraction (or the fraction of the bonds instead of the
// weighted fraction, for the Gaussian) fails.

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <cmath>

using namespace dealii;
using namespace perideal;

namespace
{
  void
  check_damage(const std::string &influence)
  {
    ParameterHandler prm;
    perideal_tests::parse_from_string(prm,
                                      R"(
      subsection Geometry
        set Box lower corner = -0.006, -0.003, -0.003
        set Box upper corner = 0.006, 0.003, 0.003
        set Subdivisions = 12, 6, 6
      end
      subsection Peridynamics
        set Horizon factor = 3.015
        set Influence function = )" + influence +
                                        R"(
      end
      subsection Output
        set Directory = out
        set Field formats = none
      end)");
    perideal_tests::QuietProblem quiet_problem(prm);
    auto                        &model = quiet_problem.problem->get_model();
    const PD::NodeSet           &nodes = model.get_nodes();
    auto                        &bonds = model.get_bonds();
    const auto                  &X     = nodes.reference_position;
    const unsigned int           n     = nodes.n_owned;

    const auto is_cut = [](const Point<3> &a, const Point<3> &b) {
      return a[0] * b[0] < 0 || (a[0] > 0 && b[0] > 0 && a[1] * b[1] < 0);
    };
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        if (bonds.intact[b] && is_cut(X[i], X[bonds.neighbor[b]]))
          bonds.break_bond(i, b, n);

    // The definition, from the positions: cells of 1 mm, delta = 3.015 mm.
    const double volume  = 1e-9;
    const double horizon = 3.015e-3;
    const auto   w       = [&](const double r) {
      return influence == "constant" ?
                       1. :
                       std::exp(-(2 * r / horizon) * (2 * r / horizon));
    };
    double       worst = 0, largest = 0;
    unsigned int flag_errors = 0, n_damaged = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        double all = 0, broken = 0;
        for (unsigned int j = 0; j < n; ++j)
          {
            const double r = X[i].distance(X[j]);
            if (j == i || r > horizon)
              continue;
            all += w(r) * volume;
            if (is_cut(X[i], X[j]))
              broken += w(r) * volume;
          }
        const double expected = broken / all;
        worst   = std::max(worst, std::abs(model.damage(i) - expected));
        largest = std::max(largest, expected);
        flag_errors += model.is_damaged(i) != (expected > 0);
        n_damaged += expected > 0;
      }
    std::cout << influence << ": " << n_damaged << " of " << n
              << " nodes damaged, largest damage " << largest
              << ", largest difference from the definition " << worst
              << std::endl;
    perideal_tests::check(largest > 0.3 && n_damaged < n,
                          influence + ": the cuts damage part of the body");
    perideal_tests::check(worst < 1e-13,
                          influence + ": damage = the broken share of the "
                                      "weighted family volume");
    perideal_tests::check(flag_errors == 0,
                          influence + ": damaged exactly where the damage "
                                      "is positive");
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  check_damage("constant");
  check_damage("gaussian");
}
