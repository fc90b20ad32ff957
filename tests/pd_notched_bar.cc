// Warren et al. (2009) section 4.3 through prm/notched_bar.prm, run with
// failure on and off. Checked from the run's own state:
//  - exactly 16,770 nodes (the paper), no broken bond at t = 0;
//  - the first broken bonds lie within two spacings of the notch tips;
//  - the tips fail before the uncracked interior, whose homogeneous
//    equivalent strain (2/3) |E_xx - E_yy| with E = (F^T F - I)/2,
//    F = I + L t, reaches 0.0042 at t_h = 5.99 us (formula below): the
//    interior probe at x = 0.06 m must break within one output interval
//    of t_h (the release waves from the free ends, 25 us away, and from
//    the notch, 60 mm away, cannot unload it earlier);
//  - at 15 us broken bonds reach across the width next to both tips;
//  - at 25 us the two ends are in different fragments with failure on, and
//    the bar is one piece with no broken bond with failure off: damage
//    enters the forces.
// The paper's picture of cracks confined to the notch plane with an intact
// bulk cannot follow from these data (the bulk reaches the critical strain
// at t_h); the test prints how far from the notch plane damage reaches
// and the fragment count, see doc/notched_bar.md.
//
// prm/notched_bar_low_rate.prm (0.35 L, t_h = 17 us, later than the
// release waves) must give that picture, checked from its run: first
// bonds within two spacings of the tips; at 15 us broken bonds across the
// width next to both tips, nodes with damage above 1/2 only within a
// horizon of the notch plane and no damage beyond a tenth of the bar; at 25 us
// exactly two fragments, each with one end, and the interior probe intact.

#include <perideal/app/application.h>
#include <perideal/pd/fragments.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

using namespace dealii;
using namespace perideal;

namespace
{
  /** Distance in the x-y plane to the nearest notch tip edge: the notch
   * face |y| = 6.415 mm for |x| <= 2.566 mm. */
  double
  distance_to_tips(const Point<3> &p)
  {
    const double dx = std::max(std::abs(p[0]) - 2.566e-3, 0.);
    const double dy = std::abs(p[1]) - 6.415e-3;
    return std::sqrt(dx * dx + dy * dy);
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
  perideal_tests::initlog();
  const std::string dir = std::string(SOURCE_DIR) + "/../prm/";

  // Homogeneous interior: p - q = (a - b) + (a^2 - b^2)/2 with a = 787.4 t,
  // b = -262.2 t, and (2/3)(p - q) = 0.0042.
  const double A = 787.4 + 262.2, B = 0.5 * (787.4 * 787.4 - 262.2 * 262.2);
  const double t_h = (-A + std::sqrt(A * A + 4 * B * 0.0063)) / (2 * B);
  std::cout << "homogeneous interior reaches E_eq = 0.0042 at " << t_h << " s"
            << std::endl;

  // The paper's bar with failure on and off, and the low-rate bar.
  for (const unsigned int run_case : {0, 1, 2})
    {
      const bool       failure_on = (run_case != 1);
      const bool       low_rate   = (run_case == 2);
      ParameterHandler prm;
      App::declare_all_parameters(prm);
      App::read_parameter_file(prm,
                               dir + (low_rate ? "notched_bar_low_rate.prm" :
                                                 "notched_bar.prm"));
      perideal_tests::set_parameter(prm,
                                    "Output/Directory",
                                    std::to_string(run_case));
      perideal_tests::set_parameter(prm, "Output/Field formats", "none");
      if (!failure_on)
        perideal_tests::set_parameter(prm, "Damage/Failure criteria", "");
      perideal_tests::QuietProblem         quiet_problem(prm);
      perideal_tests::PDProblem           &problem = *quiet_problem.problem;
      const perideal_tests::RunParameters &run     = quiet_problem.run;
      const double                         dt      = run.time_step;
      problem.initialize(dt);
      auto              &model   = problem.get_model();
      const PD::NodeSet &nodes   = model.get_nodes();
      const auto        &failure = problem.get_bond_failure();
      const std::string  tag     = low_rate   ? " (low rate)" :
                                   failure_on ? " (failure on)" :
                                                " (failure off)";

      if (run_case == 0)
        {
          perideal_tests::check(nodes.n_owned == 16770,
                                "16,770 nodes",
                                std::to_string(nodes.n_owned));
          perideal_tests::check(problem.n_broken_bonds() == 0,
                                "no broken bond at t = 0");
        }
      const auto   probe = PD::nearest_node(nodes, Point<3>(0.06, 0, 0)).first;
      double       t_first = -1, t_probe = -1, first_max_distance = 0;
      double       t_separated = -1;
      const auto   left = PD::nearest_node(nodes, Point<3>(-0.128, 0, 0)).first;
      const auto   right = PD::nearest_node(nodes, Point<3>(0.128, 0, 0)).first;
      const double spacing = nodes.spacing;
      for (unsigned int n = 1; n <= 500; ++n)
        {
          problem.advance((n - 1) * dt, dt);
          const double t = n * dt;
          if (t_first < 0 && problem.n_broken_bonds() > 0)
            {
              t_first = t;
              for (unsigned int i = 0; i < nodes.n_owned; ++i)
                if (model.damage(i) > 0)
                  first_max_distance =
                    std::max(first_max_distance,
                             distance_to_tips(nodes.reference_position[i]));
            }
          if (t_probe < 0 && model.damage(probe) > 0)
            t_probe = t;
          if (t_separated < 0 && t_first > 0 && n % 5 == 0)
            {
              const auto l =
                PD::fragment_labels(model.get_bonds(), nodes.n_owned);
              if (l[left] != l[right])
                t_separated = t;
            }
          if (failure_on && n == 300)
            {
              // 15 us: broken bonds next to the notch plane at every node
              // row of both ligaments; and how far damage reaches.
              bool   across = true;
              double max_x  = 0;
              for (const double sign : {-1., 1.})
                for (int k = 3; k <= 6; ++k)
                  {
                    bool found = false;
                    for (unsigned int i = 0; i < nodes.n_owned; ++i)
                      {
                        const Point<3> &X = nodes.reference_position[i];
                        if (std::abs(X[1] - sign * k * spacing) <
                              0.1 * spacing &&
                            std::abs(X[0]) < 2 * spacing && model.damage(i) > 0)
                          found = true;
                      }
                    across &= found;
                  }
              double max_x_any = 0;
              for (unsigned int i = 0; i < nodes.n_owned; ++i)
                {
                  const double x = std::abs(nodes.reference_position[i][0]);
                  if (model.damage(i) > 0.5)
                    max_x = std::max(max_x, x);
                  if (model.damage(i) > 0)
                    max_x_any = std::max(max_x_any, x);
                }
              std::cout << "15 us" << tag
                        << ": damage > 0.5 reaches |x| = " << max_x
                        << " m, damage > 0 |x| = " << max_x_any
                        << " m from the notch plane" << std::endl;
              perideal_tests::check(
                across,
                "15 us: broken bonds across the width from both tips" + tag);
              // Near the notch plane: the crack itself (nodes with more
              // than half their bonds broken, as on the faces of a crack)
              // within one horizon of it, and no damage at all beyond a
              // tenth of the bar length.
              if (low_rate)
                perideal_tests::check(
                  max_x <= model.get_horizon() && max_x_any <= 0.0254,
                  "15 us: the crack within a horizon of the notch plane, no "
                  "damage beyond a tenth of the bar length" +
                    tag,
                  std::to_string(max_x) + ", " + std::to_string(max_x_any));
            }
        }
      const std::vector<unsigned int> label =
        PD::fragment_labels(model.get_bonds(), nodes.n_owned);
      const unsigned int n_fragments =
        PD::count_fragments(model.get_bonds(),
                            nodes.n_owned,
                            failure.minimum_fragment_size);
      std::cout
        << tag << ": first broken bond at " << t_first << " s, at most "
        << first_max_distance
        << " m from a notch tip; interior probe breaks at " << t_probe << " s; "
        << problem.n_broken_bonds() << " broken bonds, " << n_fragments
        << " fragments at 25 us; the ends are apart (checked every 5 steps) from "
        << t_separated << " s" << std::endl;
      if (failure_on)
        perideal_tests::check(
          t_first > 0 && first_max_distance <= 2 * spacing,
          "first broken bonds within two spacings of the notch tips" + tag);
      if (run_case == 0)
        {
          perideal_tests::check(
            t_first < t_h, "the tips fail before the homogeneous interior");
          perideal_tests::check(
            std::abs(t_probe - t_h) <= 5e-7,
            "interior breaks at the homogeneous time within 0.5 us");
          perideal_tests::check(
            label[left] != label[right],
            "25 us: the two ends are in different fragments" + tag);
        }
      else if (low_rate)
        {
          perideal_tests::check(n_fragments == 2 && label[left] != label[right],
                                "25 us: two fragments, each with one end" + tag,
                                std::to_string(n_fragments));
          perideal_tests::check(t_probe < 0,
                                "the interior probe is intact" + tag);
        }
      else
        {
          perideal_tests::check(problem.n_broken_bonds() == 0 &&
                                  n_fragments == 1 &&
                                  label[left] == label[right],
                                "25 us: one piece, no broken bond" + tag);
        }
    }
}
