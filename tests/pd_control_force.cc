// The zero-energy-mode control's force against its formula. With the
// control (Silling 2017, the bond-level correction), the force density of
// node i is
//   f_i = sum_j mu w V_j [(B_i + B_j) xi + 2 G Y],   B = P K^-1 - G F,
// with G = C_s c / delta and the micromodulus c = 18 K / (pi delta^4). Two
// models on the same non-affine motion, one with C_s = 0.05 and one with
// C_s = 0, have the same F and stresses, so their forces differ by
//   G sum_j mu w V_j [2 Y - (F_i + F_j) xi],
// which this test evaluates bond by bond from the node positions and F,
// with G from the bulk modulus E / (3 (1 - 2 nu)) and the horizon.

#include <perideal/geometry/scene.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/pd/correspondence_model.h>

#include "box_nodes.h"
#include "tests.h"

#include <cmath>
#include <iostream>
#include <memory>

using namespace dealii;
using namespace perideal;

int
main()
{
  perideal_tests::initlog();

  Materials::MaterialParameters material; // E = 200 GPa, nu = 0.3

  const double dt = 1e-8;
  // A smooth non-affine motion with a node-by-node part on top.
  auto displacement = [](const Point<3> &X, const unsigned int i) {
    const double a = 1e-6;
    return Tensor<1, 3>({a * std::sin(700 * X[1]) + 0.3 * a * std::cos(37. * i),
                         a * X[0] * X[2] * 4e4 + 0.2 * a * std::sin(11. * i),
                         a * std::cos(500 * X[0]) * std::sin(900 * X[1])});
  };
  std::unique_ptr<PD::CorrespondenceModel> model[2];
  const double                             control[2] = {0.05, 0.};
  for (unsigned int m = 0; m < 2; ++m)
    {
      PD::PDParameters pd;
      pd.stabilization_coefficient = control[m];
      model[m]                     = std::make_unique<PD::CorrespondenceModel>(
        perideal_tests::box_nodes(Point<3>(0, 0, 0),
                                  Point<3>(0.006, 0.005, 0.004),
                                  {6, 5, 4}),
        pd,
        material);
      model[m]->initialize();
      const PD::NodeSet &nodes = model[m]->get_nodes();
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          const Tensor<1, 3> u = displacement(nodes.reference_position[i], i);
          model[m]->current_position[i] = nodes.reference_position[i] + u;
          model[m]->displacement[i]     = u;
          model[m]->velocity[i]         = u / dt;
        }
      model[m]->compute_deformation_gradients();
      model[m]->update_stresses(dt);
      model[m]->compute_force_densities();
    }

  const PD::CorrespondenceModel &with  = *model[0];
  const PD::NodeSet             &nodes = with.get_nodes();
  const PD::BondFamilies        &bonds = with.get_bonds();
  const double                   delta = with.get_horizon();
  const double                   K =
    material.youngs_modulus / (3 * (1 - 2 * material.poissons_ratio));
  const double G = control[0] * 18 * K / (M_PI * std::pow(delta, 4)) / delta;
  double       largest = 0, error = 0;
  for (unsigned int i = 0; i < nodes.n_owned; ++i)
    {
      Tensor<1, 3> expected;
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        {
          const unsigned int j = bonds.neighbor[b];
          const Tensor<1, 3> xi =
            nodes.reference_position[j] - nodes.reference_position[i];
          const Tensor<1, 3> Y =
            with.current_position[j] - with.current_position[i];
          expected += G * bonds.weight_of(b, nodes.volume) *
                      (2 * Y - (with.deformation_gradient(i) +
                                with.deformation_gradient(j)) *
                                 xi);
        }
      const Tensor<1, 3> difference =
        with.force_density[i] - model[1]->force_density[i];
      largest = std::max(largest, expected.norm());
      error   = std::max(error, (difference - expected).norm());
    }
  std::cout << nodes.n_owned << " nodes, horizon " << delta
            << " m: largest control force density " << largest
            << " N/m^3, largest difference from the formula " << error
            << std::endl;
  perideal_tests::check(largest > 0, "the motion has a control force");
  perideal_tests::check(error < 1e-9 * largest,
                        "the control force is G sum mu w V [2 Y - (F_i + "
                        "F_j) xi] with G = C_s (18 K / (pi delta^4)) / delta",
                        std::to_string(error / largest));
  return 0;
}
