// A notch is a void: material on its two faces does not interact. Checked
// on the notched bar of prm/notched_bar.prm (a 2 x 5 x 13 gap of cells
// through the thickness, 2 spacings wide, narrower than the horizon of
// 3.015 spacings):
//  - segment_crosses_box() on closed-form cases: through, beside, along a
//    face, touching an edge, ending on a face;
//  - the bond families equal a brute-force search over all node pairs
//    within the horizon whose segment misses the notch, pair for pair; a
//    search that ignored the notch would find more bonds (those across it,
//    counted here);
//  - no broken bond and zero damage at t = 0, also on the notch faces.

#include <perideal/app/application.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <algorithm>
#include <numeric>
#include <set>

using namespace dealii;
using namespace perideal;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
  perideal_tests::initlog();

  {
    const BoundingBox<3> box(
      std::make_pair(Point<3>(-1, -1, -1), Point<3>(1, 1, 1)));
    using PD::segment_crosses_box;
    const bool through =
      segment_crosses_box(Point<3>(-2, 0, 0), Point<3>(2, 0.5, 0), box);
    const bool diagonal =
      segment_crosses_box(Point<3>(-2, -2, 0), Point<3>(2, 2, 0.3), box);
    const bool beside =
      segment_crosses_box(Point<3>(-2, 1.5, 0), Point<3>(2, 1.2, 0), box);
    const bool along_face =
      segment_crosses_box(Point<3>(-2, 1, 0), Point<3>(2, 1, 0), box);
    const bool edge =
      segment_crosses_box(Point<3>(0, 2, 0), Point<3>(2, 0, 0), box);
    const bool ends_on_face =
      segment_crosses_box(Point<3>(-3, 0, 0), Point<3>(-1, 0, 0), box);
    const bool short_of_box =
      segment_crosses_box(Point<3>(-3, 0, 0), Point<3>(-1.5, 0, 0), box);
    perideal_tests::check(through && diagonal,
                          "segments through the box cross it");
    perideal_tests::check(!beside && !along_face && !edge && !ends_on_face &&
                            !short_of_box,
                          "segments beside it, along a face, touching an "
                          "edge or ending on a face do not");
  }

  ParameterHandler prm;
  App::declare_all_parameters(prm);
  App::read_parameter_file(prm,
                           std::string(SOURCE_DIR) + "/../prm/notched_bar.prm");
  perideal_tests::set_parameter(prm, "Output/Directory", "voids");
  perideal_tests::set_parameter(prm, "Output/Field formats", "none");
  perideal_tests::QuietProblem quiet(prm);
  perideal_tests::PDProblem   &problem = *quiet.problem;
  problem.initialize(quiet.run.time_step);
  const auto          &model = problem.get_model();
  const PD::NodeSet   &nodes = model.get_nodes();
  const auto          &bonds = model.get_bonds();
  const auto          &X     = nodes.reference_position;
  const BoundingBox<3> notch(std::make_pair(Point<3>(-2.566e-3, -6.415e-3, -1),
                                            Point<3>(2.566e-3, 6.415e-3, 1)));
  const double         horizon = model.get_horizon() * (1 + 1e-10);

  // Brute force: all pairs (i, j) within the horizon (nodes sorted by x
  // only to stop the inner scan early).
  std::set<std::pair<std::uint64_t, std::uint64_t>> expected, found;
  unsigned long                                     n_across = 0;
  std::vector<unsigned int>                         by_x(nodes.n_owned);
  std::iota(by_x.begin(), by_x.end(), 0u);
  std::sort(by_x.begin(), by_x.end(), [&](unsigned int a, unsigned int b) {
    return X[a][0] < X[b][0];
  });
  unsigned int window = 0;
  for (unsigned int p = 0; p < by_x.size(); ++p)
    {
      const unsigned int i = by_x[p];
      while (X[by_x[window]][0] < X[i][0] - horizon)
        ++window;
      for (unsigned int q = window;
           q < by_x.size() && X[by_x[q]][0] <= X[i][0] + horizon;
           ++q)
        if (const unsigned int j = by_x[q];
            i != j && X[i].distance(X[j]) <= horizon)
          {
            if (PD::segment_crosses_box(X[i], X[j], notch))
              ++n_across;
            else
              expected.emplace(nodes.global_id[i], nodes.global_id[j]);
          }
    }
  for (unsigned int i = 0; i < nodes.n_owned; ++i)
    for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
      found.emplace(nodes.global_id[i], nodes.global_id[bonds.neighbor[b]]);
  std::cout << "bonds (directed): " << found.size() << "; pairs within the "
            << "horizon across the notch, not bonds: " << n_across << std::endl;
  perideal_tests::check(found == expected && found.size() == bonds.n_bonds(),
                        "families equal the brute-force pairs that miss the "
                        "notch",
                        std::to_string(found.size()) + " vs " +
                          std::to_string(expected.size()));
  perideal_tests::check(n_across > 0,
                        "the horizon reaches across the notch (the check is "
                        "not empty)");

  double max_damage = 0;
  for (unsigned int i = 0; i < nodes.n_owned; ++i)
    max_damage = std::max(max_damage, model.damage(i));
  perideal_tests::check(problem.n_broken_bonds() == 0 && max_damage == 0,
                        "no broken bond and zero damage at t = 0");
}
