// Zero-energy modes of the correspondence model (Silling 2017): on a free
// 6 x 6 x 6 lattice (m = 3.015) the linearised stiffness (central
// finite-difference Jacobian of the internal force about the reference
// state) of the plain correspondence force state has more near-zero
// eigenvalues than the six rigid-body modes; with the bond-level
// correction exactly six remain.
// Where "near zero" comes from: on a lattice this small every node sees the
// free surface, so the spurious modes are not exactly zero but pinned only
// by the surface. The softest physical mode of a free elastic cube of side
// L = 6 dx has lambda / lambda_max ~ (pi dx c_s / (2 L c_p))^2 ~ 0.02
// (continuum estimate, c_s/c_p = 0.53 for nu = 0.3), so an eigenvalue
// below 1e-3 lambda_max is twenty times softer than any physical
// deformation: a zero-energy mode. Exact properties: a free body has
// exactly 6 rigid modes, which the correction (zero for affine motion)
// cannot remove.

#include <perideal/geometry/scene.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/pd/correspondence_model.h>

#include "tests.h"
#include <Eigen/Dense>

using namespace dealii;
using namespace perideal;

namespace
{
  /** Eigenvalues of the symmetrised stiffness, ascending, scaled by the
   * largest. */
  Eigen::VectorXd
  stiffness_spectrum(const double       stabilization,
                     const unsigned int n,
                     const double       horizon_factor)
  {
    Geometry::Scene scene;
    scene.set_box(Point<3>(0, 0, 0),
                  Point<3>(n * 1e-3, n * 1e-3, n * 1e-3),
                  {n, n, n});
    Triangulation<3> tria;
    scene.create_triangulation(tria);
    PD::PDParameters pd;
    pd.stabilization_coefficient = stabilization;
    pd.horizon_factor            = horizon_factor;
    Materials::MaterialParameters material;
    PD::CorrespondenceModel       model(PD::create_nodes(tria), pd, material);
    model.initialize();
    const PD::NodeSet &nodes = model.get_nodes();
    const unsigned int N     = nodes.n_owned;

    // Internal force for displacement u, from a stress-free reference
    // state in one step: v = u / dt makes the hypoelastic update give
    // sigma = C : sym(grad u) to first order.
    const double dt    = 1.;
    auto         force = [&](const Eigen::VectorXd &u, Eigen::VectorXd &f) {
      for (unsigned int i = 0; i < N; ++i)
        {
          for (unsigned int d = 0; d < 3; ++d)
            {
              model.displacement[i][d] = u[3 * i + d];
              model.velocity[i][d]     = u[3 * i + d] / dt;
            }
          model.current_position[i] =
            nodes.reference_position[i] + model.displacement[i];
          model.rotation[i] = model.left_stretch[i] =
            unit_symmetric_tensor<3>();
          model.material_state[i] = Materials::MaterialState();
        }
      model.compute_deformation_gradients();
      model.update_stresses(dt);
      model.compute_force_densities();
      for (unsigned int i = 0; i < N; ++i)
        for (unsigned int d = 0; d < 3; ++d)
          f[3 * i + d] = nodes.volume[i] * model.force_density[i][d];
    };

    const double    eps = 1e-9 * nodes.spacing;
    Eigen::MatrixXd J(3 * N, 3 * N);
    Eigen::VectorXd u = Eigen::VectorXd::Zero(3 * N), fp(3 * N), fm(3 * N);
    for (unsigned int k = 0; k < 3 * N; ++k)
      {
        u[k] = eps;
        force(u, fp);
        u[k] = -eps;
        force(u, fm);
        u[k]     = 0;
        J.col(k) = -(fp - fm) / (2 * eps);
      }
    const Eigen::MatrixXd S = 0.5 * (J + J.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(
      S, Eigen::EigenvaluesOnly);
    Eigen::VectorXd lambda = solver.eigenvalues();
    return lambda / lambda.cwiseAbs().maxCoeff();
  }

  unsigned int
  count_near_zero(const Eigen::VectorXd &lambda, const double tol)
  {
    unsigned int n = 0;
    for (int i = 0; i < lambda.size(); ++i)
      n += (std::abs(lambda[i]) < tol);
    return n;
  }
} // namespace

int
main()
{
  perideal_tests::initlog();
  const double          tol       = 1e-3;
  const Eigen::VectorXd plain     = stiffness_spectrum(0., 6, 3.015);
  const Eigen::VectorXd corrected = stiffness_spectrum(0.05, 6, 3.015);
  const unsigned int    n_plain   = count_near_zero(plain, tol),
                     n_corrected  = count_near_zero(corrected, tol);
  std::cout << "eigenvalues below " << tol << " lambda_max: plain " << n_plain
            << ", corrected " << n_corrected << "\nsmallest plain:";
  for (unsigned int i = 0; i < 16; ++i)
    std::cout << ' ' << plain[i];
  std::cout << "\nsmallest corrected:";
  for (unsigned int i = 0; i < 8; ++i)
    std::cout << ' ' << corrected[i];
  std::cout << std::endl;
  perideal_tests::check(n_plain > 6,
                        "plain correspondence: more than 6 near-zero modes",
                        std::to_string(n_plain));
  perideal_tests::check(n_corrected == 6,
                        "with the correction: exactly the 6 rigid modes",
                        std::to_string(n_corrected));
}
