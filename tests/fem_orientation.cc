// An initial displacement that inverts the material is refused, naming
// Initial conditions/Displacement, on a 4 x 4 x 4 Q1 box of 4 mm:
// - u_x = -2 x: F_xx = -1 everywhere, found by the set-up's check (central
//   differences of the function at the cell centres and vertices);
// - u_x = 0 for x < 1.3 mm, -1.5 mm beyond: a step between the sampled
//   points (the function's derivative is 0 at all of them), but the nodal
//   values make F_xx = 1 - 1.5 = -0.5 in the second layer of cells: found
//   by the finite element side when its forces are first computed (det F
//   <= 0 at a quadrature point), at a point of that layer;
// - u_x = 0.5 x, and u_x = -0.9 x (F_xx = 0.1, compressed, not inverted):
//   accepted.
#include <deal.II/base/conditional_ostream.h>

#include "tests.h"

#include <filesystem>
#include <regex>

using namespace perideal_tests;

namespace
{
  /** The message of initialize() with the displacement @p u, or "". */
  std::string
  start_with(const std::string &u)
  {
    dealii::ParameterHandler prm;
    parse_from_string(prm,
                      "subsection Simulation\n set Model = fem\nend\n"
                      "subsection Geometry\n"
                      " set Box upper corner = 0.004, 0.004, 0.004\n"
                      " set Subdivisions = 4, 4, 4\nend\n"
                      "subsection Initial conditions\n"
                      " set Displacement = " +
                        u +
                        "\nend\n"
                        "subsection Output\n set Directory = orientation_out\n"
                        " set Field formats = none\nend\n");
    std::ostringstream  sink;
    dealii::TimerOutput timer(sink,
                              dealii::TimerOutput::never,
                              dealii::TimerOutput::wall_times);
    try
      {
        FEProblem problem(prm, timer);
        problem.initialize(1e-9);
      }
    catch (const std::exception &e)
      {
        return e.what();
      }
    return "";
  }

  /** The x coordinate in "inverts the material (det F <= 0) at (x y z)". */
  double
  x_of(const std::string &message)
  {
    std::smatch m;
    std::regex_search(message, m, std::regex(R"(at \(([-0-9.e+]+) )"));
    return m.empty() ? -1 : std::stod(m[1]);
  }
} // namespace

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  initlog();

  const std::string named =
    "parameter 'Initial conditions/Displacement': the initial displacement "
    "inverts the material ";
  const std::string everywhere = start_with("-2*x; 0; 0");
  check(everywhere.find(named + "at (") != std::string::npos,
        "u_x = -2 x: refused at set-up, naming the parameter");
  const std::string layer = start_with("x < 0.0013 ? 0 : -0.0015; 0; 0");
  check(layer.find(named + "(det F <= 0) at (") != std::string::npos &&
          x_of(layer) > 0.001 && x_of(layer) < 0.002,
        "a step between the sampled points: refused in the inverted layer",
        layer);
  check(start_with("0.5*x; 0; 0").empty(), "u_x = 0.5 x: accepted");
  check(start_with("-0.9*x; 0; 0").empty(), "u_x = -0.9 x: accepted");
  std::filesystem::remove_all("orientation_out");
}
