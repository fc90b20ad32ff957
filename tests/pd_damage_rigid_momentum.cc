// Damage reaches the forces. A lattice is cut in two by breaking every bond
// that crosses the plane x = 0 (the pieces keep enough bonds to span 3D).
// (1) The two pieces then move apart rigidly, each with its own rotation
// and translation: exact property, rigid motion of the intact pieces gives
// zero internal force and zero stress everywhere, so nothing acts across
// the fully broken plane. (2) Random velocities for 300 steps with a
// critical stretch small enough that more bonds break on the way: linear
// momentum is still conserved to round-off, because a bond breaks as a
// whole (both directions) and every intact bond force is antisymmetric.

#include <perideal/damage/bond_failure.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

using namespace dealii;
using namespace perideal;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  const std::string scene = R"(
    subsection Geometry
      set Box lower corner = -0.005, -0.003, -0.003
      set Box upper corner = 0.005, 0.003, 0.003
      set Subdivisions = 10, 6, 6
    end
    subsection Output
      set Directory = out
      set Field formats = none
    end)";

  // (1) Two pieces in rigid motion.
  {
    ParameterHandler prm;
    perideal_tests::parse_from_string(prm, scene);
    perideal_tests::QuietProblem quiet_problem(prm);
    perideal_tests::PDProblem   &problem = *quiet_problem.problem;
    auto                        &model   = problem.get_model();
    const PD::NodeSet           &nodes   = model.get_nodes();
    auto                        &bonds   = model.get_bonds();
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        if (nodes.reference_position[i][0] *
              nodes.reference_position[bonds.neighbor[b]][0] <
            0)
          bonds.break_bond(i, b, nodes.n_owned);
    std::vector<unsigned int> all(nodes.n_owned);
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      all[i] = i;
    const unsigned int n_detached = model.update_after_bond_breaking(all);
    perideal_tests::check(n_detached == 0, "cut pieces keep 3D families");

    const double E = 200e9, force_scale = E * 1e-3 / nodes.spacing;
    const double dt        = 1e-8;
    double       max_force = 0, max_stress = 0;
    for (unsigned int n = 1; n <= 100; ++n)
      {
        for (unsigned int i = 0; i < nodes.n_owned; ++i)
          {
            const Point<3> &X    = nodes.reference_position[i];
            const double    sign = X[0] > 0 ? 1. : -1.;
            const double    th   = sign * 0.8 * n / 100.; // up to 46 degrees
            Tensor<2, 3>    Q;
            Q[0][0] = Q[1][1] = std::cos(th);
            Q[0][1]           = -std::sin(th);
            Q[1][0]           = std::sin(th);
            Q[2][2]           = 1;
            const Point<3> y =
              Point<3>(Q * X + Tensor<1, 3>({sign * 0.002 * n / 100., 0., 0.}));
            model.velocity[i]         = (y - model.current_position[i]) / dt;
            model.current_position[i] = y;
            model.displacement[i]     = y - X;
          }
        model.compute_deformation_gradients();
        model.update_stresses(dt);
        model.compute_force_densities();
        for (unsigned int i = 0; i < nodes.n_owned; ++i)
          {
            max_force  = std::max(max_force, model.force_density[i].norm());
            max_stress = std::max(max_stress, model.cauchy_stress[i].norm());
          }
      }
    std::cout << "pieces in rigid motion: max |f| / (E 1e-3 / dx) "
              << max_force / force_scale << ", max |sigma| / (E 1e-3) "
              << max_stress / (E * 1e-3) << std::endl;
    perideal_tests::check(max_force < 1e-10 * force_scale,
                          "rigid motion of the pieces: zero internal force");
    perideal_tests::check(max_stress < 1e-10 * E * 1e-3,
                          "no stress across the broken plane");
  }

  // (2) Momentum with bonds breaking.
  {
    ParameterHandler prm;
    perideal_tests::parse_from_string(prm, scene + R"(
      subsection Damage
        set Failure criteria = critical stretch
        subsection Critical stretch
          set Distribution = normal
          set Critical value = 0.0004
          set Coefficient of variation = 0.2
        end
      end)");
    perideal_tests::QuietProblem quiet_problem(prm);
    perideal_tests::PDProblem   &problem = *quiet_problem.problem;
    const double                 dt = quiet_problem.start_at_half_stable_step();
    quiet_problem.set_random_velocities(3, 2.);
    auto              &model    = problem.get_model();
    const PD::NodeSet &nodes    = model.get_nodes();
    auto               momentum = [&](double &scale) {
      Tensor<1, 3> p;
      scale = 0;
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          p += model.get_density() * nodes.volume[i] * model.velocity[i];
          scale +=
            model.get_density() * nodes.volume[i] * model.velocity[i].norm();
        }
      return p;
    };
    double             scale;
    const Tensor<1, 3> p0 = momentum(scale);
    for (unsigned int n = 0; n < 300; ++n)
      problem.advance(n * dt, dt);
    const Tensor<1, 3> p1     = momentum(scale);
    const auto         broken = problem.n_broken_bonds();
    std::cout << "random motion: " << broken
              << " bonds broken, relative change of momentum "
              << (p1 - p0).norm() / scale << std::endl;
    perideal_tests::check(broken > 100, "bonds break during the motion");
    perideal_tests::check((p1 - p0).norm() < 1e-12 * scale,
                          "linear momentum conserved to 1e-12 with damage");
  }
}
