// The coupled notched bar, prm/coupled_notched_bar.prm (peridynamics in
// |x| <= 20.5 mm, Q1 finite elements elsewhere), against the all-PD bar at
// 0.35 L (prm/notched_bar_low_rate.prm), whose figures tests/pd_notched_bar
// checks and doc/notched_bar.md records: first broken bonds at 5.1 us
// within 1.3 mm of the notch tips, the ends apart from 15.75 us (checked
// every 5 steps), exactly two fragments at 25 us, no damage beyond
// |x| = 25.4 mm at 15 us. Issue 10: first break and separation within 5%
// of those times, the first bonds within two spacings of a tip, broken
// bonds only between unslaved nodes of the PD zone and only near the notch
// plane, two fragments at 25 us with one end in each.

#include <perideal/app/simulation.h>
#include <perideal/pd/fragments.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <cmath>
#include <iostream>

using namespace dealii;
using namespace perideal;

namespace
{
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
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 2);
  perideal_tests::initlog();
  ParameterHandler prm;
  App::declare_all_parameters(prm);
  App::read_parameter_file(prm,
                           std::string(SOURCE_DIR) +
                             "/../prm/coupled_notched_bar.prm");
  std::ostringstream sink;
  TimerOutput        timer(sink, TimerOutput::never, TimerOutput::wall_times);
  App::Simulation    sim(prm, timer);
  auto              &pd    = *sim.pd_region();
  auto              &model = pd.get_model();
  const auto        &nodes = model.get_nodes();
  const auto        &bonds = model.get_bonds();
  const double       dt = 5e-8, spacing = nodes.spacing;
  std::vector<std::uint8_t> slaved(nodes.n_owned, 0);
  for (const unsigned int i : pd.slaved_nodes())
    slaved[i] = 1;
  const auto left  = PD::nearest_node(nodes, Point<3>(-0.04, 0, 0)).first;
  const auto right = PD::nearest_node(nodes, Point<3>(0.04, 0, 0)).first;
  perideal_tests::check(slaved[left] && slaved[right],
                        "the nodes at |x| = 40 mm follow the finite elements");

  sim.get_integrator().initialize(dt);
  double t_first = -1, first_distance = 0, t_separated = -1, max_x = 0;
  for (unsigned int n = 1; n <= 500; ++n)
    {
      sim.get_integrator().advance((n - 1) * dt, dt);
      const double t = n * dt;
      if (t_first < 0 && pd.n_broken_bonds() > 0)
        {
          t_first = t;
          for (unsigned int i = 0; i < nodes.n_owned; ++i)
            if (model.damage(i) > 0)
              first_distance =
                std::max(first_distance,
                         distance_to_tips(nodes.reference_position[i]));
        }
      if (t_separated < 0 && t_first > 0 && n % 5 == 0)
        {
          const auto l = PD::fragment_labels(bonds, nodes.n_owned);
          if (l[left] != l[right])
            t_separated = t;
        }
      if (n == 300)
        for (unsigned int i = 0; i < nodes.n_owned; ++i)
          if (model.damage(i) > 0)
            max_x = std::max(max_x, std::abs(nodes.reference_position[i][0]));
    }
  bool only_free = true;
  for (unsigned int i = 0; i < nodes.n_owned; ++i)
    for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
      if (!bonds.intact[b] && (slaved[i] || slaved[bonds.neighbor[b]]))
        only_free = false;
  const auto         label = PD::fragment_labels(bonds, nodes.n_owned);
  const unsigned int n_fragments =
    PD::count_fragments(bonds, nodes.n_owned, 10);
  std::cout << "first broken bond at " << t_first
            << " s (all-PD 5.1e-6), at most " << first_distance
            << " m from a tip; ends apart from " << t_separated
            << " s (all-PD 1.575e-5); " << pd.n_broken_bonds()
            << " broken bonds, " << n_fragments
            << " fragments at 25 us; damage at 15 us reaches |x| = " << max_x
            << " m" << std::endl;
  perideal_tests::check(std::abs(t_first - 5.1e-6) <= 0.05 * 5.1e-6,
                        "first broken bond within 5% of the all-PD time");
  perideal_tests::check(
    first_distance <= 2 * spacing,
    "first broken bonds within two spacings of a notch tip");
  perideal_tests::check(std::abs(t_separated - 1.575e-5) <= 0.05 * 1.575e-5,
                        "separation within 5% of the all-PD time");
  perideal_tests::check(
    only_free, "broken bonds only between unslaved nodes of the PD zone");
  perideal_tests::check(max_x > 0 && max_x <= 0.0254,
                        "15 us: no damage beyond |x| = 25.4 mm, as all-PD");
  perideal_tests::check(n_fragments == 2 && label[left] != label[right],
                        "25 us: two fragments, one end in each");
}
