// The fragments of a coupled run once a node has detached. A coupled run
// starts each fragment search from the components of the bonds with a
// slaved end (PD::permanent_components), which no failure criterion
// breaks; a node that detaches breaks every bond it has, those included,
// and the region must then search over every bond (issue 11).
//
// The coupled notched bar with a critical strain of 1e-6 breaks every
// bond between two free nodes in its first step (the initial velocity
// gradient strains them by about 1e-5). The free nodes far from the
// overlap lose their whole family and detach; some near its edge keep a
// few bonds to slaved nodes, too few for a well-conditioned K, detach too
// and break those. With Minimum fragment size = 0 each such node is a
// fragment of its own; a search that still took the slaved bonds as
// intact would join it to the slaved nodes. Checked: the case occurs
// (a node detached with a bond to a slaved node), and the region's
// fragments are those of the search over every bond, node by node.

#include <perideal/app/simulation.h>
#include <perideal/pd/fragments.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <filesystem>

using namespace dealii;
using namespace perideal;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  const MPI_Comm   comm = MPI_COMM_WORLD;
  ParameterHandler prm;
  App::declare_all_parameters(prm);
  App::read_parameter_file(prm,
                           std::string(SOURCE_DIR) +
                             "/../prm/coupled_notched_bar.prm");
  perideal_tests::set_parameter(prm, "Output/Directory", "out");
  perideal_tests::set_parameter(prm, "Output/Field formats", "none");
  perideal_tests::set_parameter(prm, "Damage/Minimum fragment size", "0");
  perideal_tests::set_parameter(prm,
                                "Damage/Equivalent strain/Critical value",
                                "1e-6");
  std::filesystem::create_directories("out");
  std::ostringstream sink;
  TimerOutput        timer(sink, TimerOutput::never, TimerOutput::wall_times);
  App::Simulation    sim(prm, timer, comm);
  PD::PeridynamicRegion &pd = *sim.pd_region();
  const double           dt = 5e-8;
  sim.get_integrator().initialize(dt);
  perideal_tests::check(pd.damage_statistics().fragments == 1,
                        "one body before the first step");

  sim.get_integrator().advance(0, dt);
  const auto                statistics = pd.damage_statistics();
  const auto               &model      = pd.get_model();
  const PD::NodeSet        &nodes      = model.get_nodes();
  const PD::BondFamilies   &bonds      = model.get_bonds();
  std::vector<std::uint8_t> slaved(nodes.n_local(), 0);
  for (const unsigned int i : pd.slaved_nodes())
    slaved[i] = 1;

  // A detached free node that had a bond to a slaved node: the case the
  // search from the slaved bonds' components would get wrong.
  unsigned int n_cut_from_slaved = 0;
  for (unsigned int i = 0; i < nodes.n_owned; ++i)
    if (model.detached[i] && !slaved[i])
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        if (slaved[bonds.neighbor[b]])
          {
            ++n_cut_from_slaved;
            break;
          }
  perideal_tests::check(n_cut_from_slaved > 0,
                        "a node with bonds to slaved nodes detached");
  perideal_tests::check(statistics.broken_bonds > 0 && statistics.fragments > 1,
                        "the first step broke the free bonds");

  const PD::Fragments every_bond =
    PD::find_fragments(nodes, bonds, 0, nullptr, nullptr);
  const PD::Fragments &region = pd.get_fragments();
  perideal_tests::check(region.n_fragments == every_bond.n_fragments &&
                          region.fragment_of_node ==
                            every_bond.fragment_of_node,
                        "the region's fragments are those of every bond",
                        std::to_string(region.n_fragments) + " against " +
                          std::to_string(every_bond.n_fragments));
}
