// The fragment search from the components of the bonds that cannot break
// (PD::permanent_components, used by a coupled run for the slaved nodes'
// bonds) gives what the search over every bond gives. A lattice has two
// end slabs marked permanent (like the overlaps of a coupling); bonds are
// broken only where neither end is permanent: (0) none, one fragment;
// (1) every bond across x = 0, which leaves exactly two fragments, each
// holding one slab; (2) random fractions of the remaining free bonds, with
// small pieces cut loose. In
// every case each node gets the same fragment number both ways, on two
// threads (the lattice is large enough for two ranges of nodes) and on one,
// and the fragments are the components of the plain serial union
// (PD::fragment_labels).

#include <perideal/pd/fragments.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include "tests.h"

#include <map>
#include <random>

using namespace dealii;
using namespace perideal;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 2);
  perideal_tests::initlog();
  ParameterHandler prm;
  perideal_tests::parse_from_string(prm, R"(
    subsection Geometry
      set Box lower corner = -0.016, -0.008, -0.008
      set Box upper corner = 0.016, 0.008, 0.008
      set Subdivisions = 32, 16, 16
    end
    subsection Output
      set Directory = out
      set Field formats = none
    end)");
  perideal_tests::QuietProblem quiet_problem(prm);
  perideal_tests::PDProblem   &problem = *quiet_problem.problem;
  auto                        &model   = problem.get_model();
  const PD::NodeSet           &nodes   = model.get_nodes();
  auto                        &bonds   = model.get_bonds();

  std::vector<std::uint8_t> permanent(nodes.n_local(), 0);
  unsigned int              n_permanent = 0;
  for (unsigned int l = 0; l < nodes.n_local(); ++l)
    if (std::abs(nodes.reference_position[l][0]) > 0.0115)
      {
        permanent[l] = 1;
        ++n_permanent;
      }
  perideal_tests::check(n_permanent > 0 && n_permanent < nodes.n_owned,
                        "two permanent end slabs");
  const PD::PermanentComponents base =
    PD::permanent_components(nodes, bonds, permanent);

  const auto same_both_ways = [&](const std::string &what,
                                  const unsigned int expected) {
    const PD::Fragments plain = PD::find_fragments(nodes, bonds, 0, nullptr);
    const PD::Fragments from_base =
      PD::find_fragments(nodes, bonds, 0, nullptr, &base);
    perideal_tests::check(plain.n_fragments == from_base.n_fragments &&
                            plain.fragment_of_node ==
                              from_base.fragment_of_node,
                          what + ": the same fragment of every node");
    MultithreadInfo::set_thread_limit(1);
    const PD::Fragments one_thread =
      PD::find_fragments(nodes, bonds, 0, nullptr, &base);
    MultithreadInfo::set_thread_limit(2);
    perideal_tests::check(one_thread.n_fragments == plain.n_fragments &&
                            one_thread.fragment_of_node ==
                              plain.fragment_of_node,
                          what + ": the same on one thread");
    // The same partition as the serial union: label <-> fragment is one
    // to one.
    const std::vector<unsigned int> label =
      PD::fragment_labels(bonds, nodes.n_owned);
    std::map<unsigned int, unsigned int> fragment_of_label, label_of_fragment;
    bool                                 same_partition = true;
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      {
        const unsigned int f = plain.fragment_of_node[i];
        same_partition &=
          fragment_of_label.emplace(label[i], f).first->second == f &&
          label_of_fragment.emplace(f, label[i]).first->second == label[i];
      }
    perideal_tests::check(same_partition &&
                            fragment_of_label.size() == plain.n_fragments,
                          what + ": the components of the serial union");
    if (expected > 0)
      perideal_tests::check(plain.n_fragments == expected,
                            what + ": the expected count");
  };

  // (0) Nothing broken: one body.
  same_both_ways("no bond broken", 1);

  // (1) The cut across x = 0.
  for (unsigned int i = 0; i < nodes.n_owned; ++i)
    for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
      if (bonds.intact[b] &&
          nodes.reference_position[i][0] *
              nodes.reference_position[bonds.neighbor[b]][0] <
            0)
        bonds.break_bond(i, b, nodes.n_owned);
  same_both_ways("cut at x = 0", 2);

  // (2) Random free bonds, more each round, until pieces come loose.
  std::mt19937                           random(7);
  std::uniform_real_distribution<double> uniform(0., 1.);
  for (const double fraction : {0.2, 0.5, 0.8, 0.97})
    {
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
          {
            const unsigned int j = bonds.neighbor[b];
            if (bonds.intact[b] && j > i && !permanent[i] && !permanent[j] &&
                uniform(random) < fraction)
              bonds.break_bond(i, b, nodes.n_owned);
          }
      same_both_ways("random free bonds broken, fraction " +
                       std::to_string(fraction),
                     0);
    }
  const PD::Fragments last = PD::find_fragments(nodes, bonds, 0, nullptr);
  perideal_tests::check(last.n_fragments > 2,
                        "the random breaks cut pieces loose");
}
