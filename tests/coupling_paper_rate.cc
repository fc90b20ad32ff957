// prm/coupled_notched_bar_paper_rate.prm: the coupled notched bar at the
// paper's L, a scene its PD zone cannot hold. The homogeneous bulk reaches
// E_eq = 0.0042 at t_h = 5.99 us (doc/notched_bar.md: F = I + L t), also in
// the overlap, where bonds may not break (issue 10): the run must warn
// exactly once, within 0.5 us of 6 us, naming a node outside the PD zone
// (|x| > 20.528 mm) and inside the overlap and ghost layer (3 horizons of
// 7.737 mm beyond it), and count such bonds in statistics.csv. Before
// that, the bulk reaches the yield strength at sigma_xx = E L_xx t = 255 MPa,
// t = 4.69 us (uniaxial stress: L has the lateral ratio nu), which the
// elastic finite elements cannot follow: one warning within 0.3 us of it
// (output steps are 0.25 us apart).

#include <perideal/app/application.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <cmath>
#include <iostream>
#include <regex>
#include <sstream>

using namespace dealii;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 2);
  perideal_tests::initlog();
  const std::string file =
    std::string(SOURCE_DIR) + "/../prm/coupled_notched_bar_paper_rate.prm";
  ParameterHandler prm;
  perideal::App::declare_all_parameters(prm);
  perideal::App::read_parameter_file(prm, file);
  perideal_tests::set_parameter(prm, "Simulation/End time", "7e-6");
  perideal_tests::set_parameter(prm, "Output/Directory", "paper_rate");
  perideal_tests::set_parameter(prm, "Output/Field formats", "none");
  perideal_tests::set_parameter(prm, "Output/Print timing summary", "false");
  std::ostringstream screen;
  auto              *old  = std::cout.rdbuf(screen.rdbuf());
  const int          code = perideal::App::run_scene(prm, file);
  std::cout.rdbuf(old);
  perideal_tests::check(code == 0, "run completes");

  const std::string text = screen.str();
  const std::regex  warning(
    "Warning: at t = ([-+.e0-9]+) s a bond with an end in the overlap[^\\n]*"
     "at the node at \\(([-+.e0-9]+) ([-+.e0-9]+) ([-+.e0-9]+)\\)");
  unsigned int n = 0;
  double       t = -1, x = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), warning);
       it != std::sregex_iterator();
       ++it, ++n)
    {
      t = std::stod((*it)[1]);
      x = std::stod((*it)[2]);
    }
  std::cout << n << " warning(s), at t = " << t << " s, node at x = " << x
            << " m" << std::endl;
  perideal_tests::check(n == 1, "the overlap warning appears once");
  perideal_tests::check(std::abs(t - 6e-6) <= 0.5e-6,
                        "the warning comes within 0.5 us of 6 us");
  perideal_tests::check(std::abs(x) > 20.528e-3 &&
                          std::abs(x) < 20.528e-3 + 3 * 7.737e-3,
                        "it names a node of the overlap or the ghost layer");
  const std::regex yield(
    "Warning: at t = ([-+.e0-9]+) s the von Mises stress of the finite elements");
  unsigned int n_yield = 0;
  double       t_yield = -1;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), yield);
       it != std::sregex_iterator();
       ++it, ++n_yield)
    t_yield = std::stod((*it)[1]);
  std::cout << n_yield << " yield warning(s), at t = " << t_yield << " s"
            << std::endl;
  perideal_tests::check(n_yield == 1 &&
                          std::abs(t_yield - 255e6 / (69e9 * 787.4)) <= 0.3e-6,
                        "the finite elements' yield warning appears once, at "
                        "the homogeneous yield time");
  const auto rows = perideal_tests::read_csv("paper_rate/statistics.csv");
  perideal_tests::check(rows.back().at("overlap_critical_bonds") > 0,
                        "statistics.csv counts the overlap bonds at their "
                        "criterion");
}
