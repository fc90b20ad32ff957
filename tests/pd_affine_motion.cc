// Affine motion y = H x + c (random stretch and shear composed with a
// 90-degree rotation): the deformation gradient of every node, surface and
// notch nodes included, must equal H. Exact property of eq. 14: for
// Y = H xi, sum w V Y (x) xi = H K, so F = H K K^-1 = H up to round-off.

#include <perideal/geometry/scene.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/pd/correspondence_model.h>

#include <deal.II/base/tensor.h>

#include "box_nodes.h"
#include "tests.h"

#include <random>

using namespace dealii;
using namespace perideal;

int
main()
{
  perideal_tests::initlog();

  PD::PDParameters              pd;
  Materials::MaterialParameters material;
  PD::CorrespondenceModel       model(
    perideal_tests::box_nodes(Point<3>(0, 0, 0),
                              Point<3>(0.010, 0.008, 0.006),
                              {10, 8, 6},
                              {BoundingBox<3>(
                                std::make_pair(Point<3>(0.004, -1, -1),
                                               Point<3>(0.006, 0.003, 1)))}),
    pd,
    material);
  model.initialize();

  std::mt19937                           rng(42);
  std::uniform_real_distribution<double> r(-0.3, 0.3);
  Tensor<2, 3>                           U = unit_symmetric_tensor<3>();
  for (unsigned int a = 0; a < 3; ++a)
    for (unsigned int b = 0; b < 3; ++b)
      U[a][b] += r(rng);
  // 90 degrees about z.
  Tensor<2, 3> Q;
  Q[0][1]              = -1;
  Q[1][0]              = 1;
  Q[2][2]              = 1;
  const Tensor<2, 3> H = Q * U;
  const Tensor<1, 3> c({0.1, -0.2, 0.3});
  const PD::NodeSet &nodes = model.get_nodes();
  for (unsigned int i = 0; i < nodes.n_owned; ++i)
    {
      model.current_position[i] = Point<3>(H * nodes.reference_position[i] + c);
      model.displacement[i] =
        model.current_position[i] - nodes.reference_position[i];
    }
  model.compute_deformation_gradients();

  double max_error = 0;
  for (unsigned int i = 0; i < nodes.n_owned; ++i)
    max_error = std::max(max_error,
                         (model.deformation_gradient(i) - H).norm() / H.norm());
  std::cout << "nodes " << nodes.n_owned << ", max relative error of F "
            << max_error << std::endl;
  perideal_tests::check(nodes.n_owned == 10 * 8 * 6 - 2 * 3 * 6,
                        "notch removes 2 x 3 x 6 cells",
                        std::to_string(nodes.n_owned));
  perideal_tests::check(max_error < 1e-12,
                        "F equals H at every node to 1e-12",
                        std::to_string(max_error));
}
