// The peridynamic side on two MPI processes against one: the notched bar
// (prm/notched_bar.prm) to 10 us, through crack initiation and the bulk
// failure at 6 us. Exact property of the design: families are summed in
// the same (Morton) order on any partition, ghost values are copies, and
// critical values depend on global identities only, so probes.csv must be
// identical digit for digit, and statistics.csv too but for the energies,
// which are sums over processes added in another order (1e-12 relative).
// The fragments at 10 us, found where the nodes are (labels exchanged
// between the processes), must give every node the same fragment number on
// 1 and 2 processes, and their count must equal that of a plain union-find
// over the whole body on one process (PD::count_fragments).

#include <perideal/pd/fragments.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <cstdint>
#include <fstream>
#include <map>

using namespace dealii;
using namespace perideal;

namespace
{
  /** Runs the scene; returns, on rank 0 of @p comm, the fragment number
   * of every node by global id at the end, and the union-find count. */
  std::map<std::uint64_t, unsigned int>
  run(const MPI_Comm comm, const std::string &directory, unsigned int &count)
  {
    ParameterHandler prm;
    App::declare_all_parameters(prm);
    App::read_parameter_file(prm,
                             std::string(SOURCE_DIR) +
                               "/../prm/notched_bar.prm");
    perideal_tests::set_parameter(prm, "Output/Directory", directory);
    perideal_tests::set_parameter(prm, "Output/Field formats", "none");
    perideal_tests::QuietProblem quiet(prm, comm);
    auto                        &problem = *quiet.problem;
    const double                 dt      = quiet.run.time_step;
    problem.initialize(dt);
    problem.write_output(0, 0, dt, 0);
    for (unsigned int n = 1; n <= 200; ++n)
      {
        problem.advance((n - 1) * dt, dt);
        if (n % 10 == 0)
          problem.write_output(n, n * dt, dt, 0);
      }
    const auto &nodes = problem.get_model().get_nodes();
    std::vector<std::pair<std::uint64_t, unsigned int>> mine;
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      mine.emplace_back(nodes.global_id[i],
                        problem.get_fragments().fragment_of_node[i]);
    count =
      PD::count_fragments(problem.get_model().get_bonds(),
                          nodes.n_owned,
                          problem.get_bond_failure().minimum_fragment_size);
    std::map<std::uint64_t, unsigned int> all;
    for (const auto &list : Utilities::MPI::gather(comm, mine, 0))
      all.insert(list.begin(), list.end());
    return all;
  }

  std::string
  contents(const std::string &file)
  {
    std::ifstream      in(file);
    std::ostringstream out;
    out << in.rdbuf();
    return out.str();
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  std::map<std::uint64_t, unsigned int> one_fragments;
  unsigned int                          union_find_count = 0, unused = 0;
  if (root)
    {
      perideal_tests::initlog();
      one_fragments = run(MPI_COMM_SELF, "one_process", union_find_count);
    }
  const auto two_fragments = run(MPI_COMM_WORLD, "two_processes", unused);
  if (!root)
    return 0;
  perideal_tests::check(Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD) == 2,
                        "two processes");
  const std::string a = contents("one_process/probes.csv"),
                    b = contents("two_processes/probes.csv");
  perideal_tests::check(!a.empty() && a == b,
                        "probes.csv identical on 1 and 2 processes");
  const auto one  = perideal_tests::read_csv("one_process/statistics.csv");
  const auto rows = perideal_tests::read_csv("two_processes/statistics.csv");
  bool       same = !rows.empty() && one.size() == rows.size();
  for (unsigned int k = 0; same && k < rows.size(); ++k)
    for (const auto &entry : rows[k])
      {
        const double x = one[k].at(entry.first), y = entry.second;
        const bool   energy = entry.first.find("energy") != std::string::npos ||
                            entry.first == "external_work";
        same &= energy ?
                  std::abs(x - y) <= 1e-12 * std::max(std::abs(x), 1e-30) :
                  x == y;
      }
  perideal_tests::check(same, "statistics.csv the same on 1 and 2 processes");
  // The figures a fracture study reads, explicitly: broken bonds at 5 us
  // (step 100) and the separation, the first output with more than one
  // fragment.
  auto at_5us = [](const auto &table) {
    for (const auto &row : table)
      if (row.at("step") == 100)
        return row.at("broken_bonds");
    return -1.;
  };
  auto separation = [](const auto &table) {
    for (const auto &row : table)
      if (row.at("fragments") > 1)
        return row.at("time");
    return -1.;
  };
  perideal_tests::check(at_5us(one) > 0 && at_5us(one) == at_5us(rows),
                        "broken bonds at 5 us identical on 1 and 2 processes");
  perideal_tests::check(separation(one) > 0 &&
                          separation(one) == separation(rows),
                        "separation (first output with two fragments) at the "
                        "same time on 1 and 2 processes");
  std::cout << "broken bonds at 10 us: " << rows.back().at("broken_bonds")
            << ", fragments " << rows.back().at("fragments") << std::endl;
  perideal_tests::check(rows.back().at("broken_bonds") > 1000,
                        "bonds broke during the run");
  perideal_tests::check(rows.back().at("fragments") == union_find_count &&
                          union_find_count > 1,
                        "fragment count equals a union-find over the body",
                        std::to_string(union_find_count));
  perideal_tests::check(one_fragments.size() == 16770 &&
                          one_fragments == two_fragments,
                        "every node in the same fragment on 1 and 2 "
                        "processes");
}
