// The peridynamic field frame holds the state of the step it is taken at.
// A lattice moves with random velocities while bonds break (critical
// stretch), and a frame is taken every 25 steps: each column must equal the
// node's value to Float32 precision, computed here from the model's own
// arrays by the definitions (|u|, |v|, sigma, von Mises sqrt(3/2 s:s),
// E = (F^T F - I)/2, the damage of eq. 29 summed over the family). The
// damage column is kept between frames while no bond breaks: a frame after
// bonds broke must show the new damage (a stale column fails), and a frame
// without new broken bonds the same.

#include <perideal/time_integration/field_frame.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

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
      set Box lower corner = -0.005, -0.003, -0.003
      set Box upper corner = 0.005, 0.003, 0.003
      set Subdivisions = 10, 6, 6
    end
    subsection Damage
      set Failure criteria = critical stretch
      subsection Critical stretch
        set Critical value = 0.0004
      end
    end
    subsection Output
      set Directory = out
      set Field formats = none
    end)");
  perideal_tests::QuietProblem quiet_problem(prm);
  perideal_tests::PDProblem   &problem = *quiet_problem.problem;
  const double                 dt = quiet_problem.start_at_half_stable_step();
  quiet_problem.set_random_velocities(5, 2.);
  auto              &model = problem.get_model();
  const PD::NodeSet &nodes = model.get_nodes();
  const auto        &bonds = model.get_bonds();
  const unsigned int n     = nodes.n_owned;

  TimeIntegration::FieldFrame frame;
  const auto                  column = [&](const std::string &name) {
    for (unsigned int c = 0; c < frame.names.size(); ++c)
      if (frame.names[c] == name)
        return c;
    AssertThrow(false, ExcMessage("no column " + name));
    return 0u;
  };
  // Largest error of a column against its value, relative to the largest
  // value (at least the Float32 rounding of 1 for a column that is zero).
  const auto error = [&](const std::string &name, const auto &value) {
    const unsigned int c     = column(name);
    double             worst = 0, largest = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        worst   = std::max(worst, std::abs(frame.at(i, c) - value(i)));
        largest = std::max(largest, std::abs(value(i)));
      }
    return worst / std::max(largest, 1.);
  };
  const char   *axes             = "xyz";
  double        worst_kinematics = 0, worst_stress = 0, worst_damage = 0;
  unsigned int  frames_after_breaking = 0, frames_without = 0;
  double        largest_damage = 0;
  unsigned long broken_before  = 0;
  for (unsigned int step = 0; step <= 300; ++step)
    {
      if (step % 25 == 0 || step > 280)
        {
          problem.field_frame(frame);
          const unsigned long broken = problem.n_broken_bonds();
          (broken > broken_before ? frames_after_breaking : frames_without) +=
            step > 0;
          broken_before = broken;
          for (unsigned int d = 0; d < 3; ++d)
            {
              worst_kinematics = std::max(
                {worst_kinematics,
                 error(std::string("displacement_") + axes[d],
                       [&](unsigned int i) {
                         return model.displacement[i][d];
                       }),
                 error(std::string("velocity_") + axes[d],
                       [&](unsigned int i) { return model.velocity[i][d]; })});
              for (unsigned int e = d; e < 3; ++e)
                {
                  const std::string ij = std::string(1, axes[d]) + axes[e];
                  worst_stress         = std::max(
                    {worst_stress,
                             error("stress_" + ij,
                           [&](unsigned int i) {
                             return model.cauchy_stress[i][d][e];
                           }),
                             error("strain_" + ij, [&](unsigned int i) {
                       const Tensor<2, 3> F = model.deformation_gradient(i);
                       return 0.5 * ((transpose(F) * F)[d][e] - (d == e));
                     })});
                }
            }
          worst_stress =
            std::max(worst_stress, error("von_mises", [&](unsigned int i) {
                       const SymmetricTensor<2, 3> s =
                         deviator(model.cauchy_stress[i]);
                       return std::sqrt(1.5 * (s * s));
                     }));
          worst_damage = std::max(
            worst_damage, error("damage", [&](unsigned int i) {
              if (model.detached[i])
                return 1.;
              double all = 0, intact = 0;
              for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1];
                   ++b)
                {
                  all += nodes.volume[bonds.neighbor[b]];
                  intact += bonds.intact[b] * nodes.volume[bonds.neighbor[b]];
                }
              largest_damage = std::max(largest_damage, 1. - intact / all);
              return 1. - intact / all;
            }));
        }
      problem.advance(step * dt, dt);
    }
  std::cout << "frames after new broken bonds: " << frames_after_breaking
            << ", without: " << frames_without << "; largest damage "
            << largest_damage << std::endl;
  perideal_tests::check(frames_after_breaking >= 2 && frames_without >= 1 &&
                          largest_damage > 0.05,
                        "frames taken while bonds break and after");
  perideal_tests::check(worst_kinematics < 2e-7,
                        "displacement and velocity columns to Float32");
  perideal_tests::check(worst_stress < 2e-7,
                        "stress, strain and von Mises columns to Float32");
  perideal_tests::check(worst_damage < 2e-7,
                        "damage column follows the broken bonds");
}
