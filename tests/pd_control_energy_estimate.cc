// The control energy's family sums from the force pass
// (CorrespondenceModel::compute_force_densities with family sums, which the
// energy check and the output rows use) equal those that
// stabilization_energy() evaluates bond by bond, sum_j w |Y - F_i xi|^2.
// The force pass takes them from sum_j w |Y|^2 and the identity that F
// minimises the sum, except at the nodes whose family changed after F
// (bonds broke in between), where it sums bond by bond. Checked on a
// 12 x 6 x 6 lattice with free surfaces for (1) an affine motion (rotation
// and stretch, no control energy: both forms must give 0 to round-off of
// the control energy at unit strain), (2) that motion with a random
// non-affine part of 1e-2 of the spacing added, (3) after breaking some
// bonds with F still that of the families before (the forces of a step in
// which bonds broke) and (4) with F of the new families: both forms
// within 1e-8 of each other and within 1e-12 of the scale. Dropping the
// H : (H K) term, using sum w |Y|^2 without the terms in tr N and tr K, or
// the identity at the changed families, fails by orders of magnitude.

#include <perideal/pd/pd_region.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <random>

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
      set Box lower corner = -0.006, -0.003, -0.003
      set Box upper corner = 0.006, 0.003, 0.003
      set Subdivisions = 12, 6, 6
    end
    subsection Output
      set Directory = out
      set Field formats = none
    end)");
  perideal_tests::QuietProblem quiet_problem(prm);
  perideal_tests::PDProblem   &problem = *quiet_problem.problem;
  auto                        &model   = problem.get_model();
  const PD::NodeSet           &nodes   = model.get_nodes();
  const unsigned int           n       = nodes.n_owned;

  // Rotation by 0.3 rad about (1, 2, 2)/3 times a stretch.
  Tensor<1, 3> axis({1. / 3, 2. / 3, 2. / 3});
  const double c = std::cos(0.3), s = std::sin(0.3);
  Tensor<2, 3> R;
  for (unsigned int a = 0; a < 3; ++a)
    for (unsigned int b = 0; b < 3; ++b)
      R[a][b] = (a == b ? c : 0.) + (1 - c) * axis[a] * axis[b];
  R[0][1] -= s * axis[2];
  R[1][0] += s * axis[2];
  R[0][2] += s * axis[1];
  R[2][0] -= s * axis[1];
  R[1][2] -= s * axis[0];
  R[2][1] += s * axis[0];
  Tensor<2, 3> U = unit_symmetric_tensor<3>();
  U[0][0] += 2e-3;
  U[1][2] = U[2][1]    = -1e-3;
  const Tensor<2, 3> F = R * U;

  // The control energy of |Y - F xi| = |xi| at every bond (unit strain):
  // the scale of the round-off.
  const auto         &bonds = model.get_bonds();
  std::vector<double> unit(n, 0.);
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
      unit[i] += bonds.weight_of(b, nodes.volume) *
                 (nodes.reference_position[bonds.neighbor[b]] -
                  nodes.reference_position[i])
                   .norm_square();
  const double scale = model.stabilization_energy(&unit);

  std::vector<double> sums(n);
  auto                both =
    [&](const std::string &what, const bool affine, const bool new_F) {
      for (unsigned int i = 0; i < nodes.n_local(); ++i)
        model.displacement[i] =
          model.current_position[i] - nodes.reference_position[i];
      if (new_F)
        model.compute_deformation_gradients();
      model.compute_force_densities(sums);
      const double estimate = model.stabilization_energy(&sums);
      const double exact    = model.stabilization_energy();
      if (affine)
        perideal_tests::check(std::abs(estimate) < 1e-13 * scale &&
                                std::abs(exact) < 1e-13 * scale,
                              what + ": both forms give 0");
      else
        perideal_tests::check(exact > 1e-6 * scale &&
                                std::abs(estimate - exact) < 1e-12 * scale &&
                                std::abs(estimate - exact) < 1e-8 * exact,
                              what + ": both forms agree");
    };

  for (unsigned int i = 0; i < nodes.n_local(); ++i)
    model.current_position[i] = Point<3>(F * nodes.reference_position[i]);
  both("affine motion", true, true);

  std::mt19937                           random(7);
  std::uniform_real_distribution<double> noise(-1., 1.);
  for (unsigned int i = 0; i < nodes.n_local(); ++i)
    for (unsigned int d = 0; d < 3; ++d)
      model.current_position[i][d] += 1e-2 * nodes.spacing * noise(random);
  both("non-affine motion", false, true);

  // Break every seventh bond of the first half of the nodes (and its
  // reverse); the shape tensors of both ends follow.
  std::vector<std::uint8_t> changed(n, 0);
  for (unsigned int i = 0; i < n / 2; ++i)
    for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
      if ((b % 7) == 0 && bonds.neighbor[b] < n && bonds.intact[b])
        {
          changed[i] = changed[bonds.neighbor[b]] = 1;
          model.get_bonds().break_bond(i, b, n);
        }
  std::vector<unsigned int> queue;
  for (unsigned int i = 0; i < n; ++i)
    if (changed[i])
      queue.push_back(i);
  model.update_after_bond_breaking(queue);
  both("non-affine motion, bonds broken after F", false, false);
  both("non-affine motion, bonds broken, new F", false, true);
}
