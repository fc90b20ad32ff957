// Rigid motion of a stress-free body: a translation plus a rotation through
// 120 degrees about an oblique axis, prescribed at every node over 200
// steps. Exact property: rigid motion strains nothing, so the objective
// update keeps the stress zero and the internal force vanishes. The
// tolerance is relative to the force density scale |sigma|/dx of a 1e-3
// strain state (|sigma| = E 1e-3).

#include <perideal/geometry/scene.h>
#include <perideal/materials/flanagan_taylor.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/pd/correspondence_model.h>

#include "box_nodes.h"
#include "tests.h"

using namespace dealii;
using namespace perideal;

int
main()
{
  perideal_tests::initlog();

  PD::PDParameters              pd;
  Materials::MaterialParameters material; // E = 200 GPa, nu = 0.3
  PD::CorrespondenceModel       model(
    perideal_tests::box_nodes(Point<3>(-0.004, -0.003, -0.002),
                              Point<3>(0.004, 0.003, 0.002),
                              {8, 6, 4}),
    pd,
    material);
  model.initialize();
  const PD::NodeSet &nodes = model.get_nodes();

  const double dt = 1e-8, n_steps = 200;
  Tensor<1, 3> axis({1., 2., 3.});
  axis /= axis.norm();
  Tensor<2, 3> axis_cross;
  axis_cross[0][1] = -axis[2];
  axis_cross[0][2] = axis[1];
  axis_cross[1][0] = axis[2];
  axis_cross[1][2] = -axis[0];
  axis_cross[2][0] = -axis[1];
  axis_cross[2][1] = axis[0];
  auto position    = [&](const Point<3> &X, const double t) {
    const double theta = (2. * M_PI / 3.) * t / (n_steps * dt);
    // Rodrigues' rotation formula.
    const Tensor<2, 3> Q = Tensor<2, 3>(unit_symmetric_tensor<3>()) +
                           std::sin(theta) * axis_cross +
                           (1 - std::cos(theta)) * axis_cross * axis_cross;
    return Point<3>(Q * X +
                    Tensor<1, 3>({0.5, -0.1, 0.2}) * t / (n_steps * dt));
  };

  const double force_scale  = material.youngs_modulus * 1e-3 / nodes.spacing;
  const double stress_scale = material.youngs_modulus * 1e-3;
  double       max_force = 0, max_stress = 0;
  for (unsigned int n = 1; n <= n_steps; ++n)
    {
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          const Point<3> y  = position(nodes.reference_position[i], n * dt);
          model.velocity[i] = (y - model.current_position[i]) / dt;
          model.current_position[i] = y;
          model.displacement[i]     = y - nodes.reference_position[i];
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
  std::cout << "max |f| / (|sigma|/dx) = " << max_force / force_scale
            << ", max |sigma| / |sigma_1e-3| = " << max_stress / stress_scale
            << std::endl;
  perideal_tests::check(max_force < 1e-10 * force_scale,
                        "internal force vanishes to 1e-10 of the force scale",
                        std::to_string(max_force / force_scale));
  perideal_tests::check(max_stress < 1e-10 * stress_scale,
                        "stress stays zero to 1e-10 of the stress scale",
                        std::to_string(max_stress / stress_scale));
}
