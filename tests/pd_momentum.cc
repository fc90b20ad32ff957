// Free body with random initial velocities, 1000 steps of the modified
// central difference: exact properties of the scheme with the
// correspondence force state (pairwise antisymmetric bond forces, and a
// torque-free force state because sigma is symmetric and F uses the same
// bond weights) are that linear momentum sum m v and angular momentum
// sum m y x v (y^{n+1} x v^{n+1} = y^n x v^{n+1}, the invariant of the
// scheme) are conserved up to round-off.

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
      set Box lower corner = -0.004, -0.003, -0.0025
      set Box upper corner = 0.004, 0.003, 0.0025
      set Subdivisions = 8, 6, 5
      set Notches = -0.001, -1, -1, 0.001, 0, 1
    end
    subsection Material
      set Density = 7800
    end
    subsection Output
      set Directory = .
      set Field formats = none
    end
  )");
  perideal_tests::QuietProblem quiet_problem(prm);
  perideal_tests::PDProblem   &problem = *quiet_problem.problem;
  const double                 dt = quiet_problem.start_at_half_stable_step();
  quiet_problem.set_random_velocities(7, 1.);

  PD::CorrespondenceModel &model = problem.get_model();
  const PD::NodeSet       &nodes = model.get_nodes();

  auto momenta = [&](double &scale_p, double &scale_l) {
    Tensor<1, 3> p, l;
    scale_p = scale_l = 0;
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      {
        const double m = model.get_density() * nodes.volume[i];
        p += m * model.velocity[i];
        l += m * cross_product_3d(Tensor<1, 3>(model.current_position[i]),
                                  model.velocity[i]);
        scale_p += m * model.velocity[i].norm();
        scale_l +=
          m * model.current_position[i].norm() * model.velocity[i].norm();
      }
    return std::make_pair(p, l);
  };
  double     sp, sl;
  const auto initial = momenta(sp, sl);
  for (unsigned int n = 0; n < 1000; ++n)
    problem.advance(n * dt, dt);
  const auto   final_ = momenta(sp, sl);
  const double dp     = (final_.first - initial.first).norm() / sp;
  const double dl     = (final_.second - initial.second).norm() / sl;
  double       max_u  = 0;
  for (unsigned int i = 0; i < nodes.n_owned; ++i)
    max_u = std::max(max_u, model.displacement[i].norm());
  std::cout << "relative change of linear momentum " << dp
            << ", of angular momentum " << dl << ", max |u|/dx "
            << max_u / nodes.spacing << std::endl;
  perideal_tests::check(max_u > 0.01 * nodes.spacing, "the body deforms");
  perideal_tests::check(dp < 1e-12,
                        "linear momentum conserved to 1e-12",
                        std::to_string(dp));
  perideal_tests::check(dl < 1e-9,
                        "angular momentum conserved to 1e-9",
                        std::to_string(dl));
}
