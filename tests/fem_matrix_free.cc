// The matrix-free internal force (FEM::MatrixFreeInternalForce, used by the
// finite element region) against the cell-loop assembly it replaced
// (FEM::InternalForce, kept as the reference): both integrate the same
// weak form -int w grad(phi_i) : P dV with the same Gauss rule and condense
// the same hanging-node constraints, so they agree to round-off. Checked on
// a box mesh refined locally twice (hanging nodes of two levels), p = 1 to
// 4, the linear and the St. Venant-Kirchhoff law, a smooth but irregular
// displacement with gradients of order 0.1 (SVK differs from linear by
// 10%), a blending weight w between 0.05 and 0.95, and, for p = 1, 2, the
// stiffness-proportional damping and the bulk viscosity with a velocity
// field that compresses part of the body; for p = 1, 2 without damping
// also a weight that is 1 in part of the body, where the cell loop's
// linear law goes through shared element stiffness matrices (f = -K u):
// - force: max |f_mf - f_ref| / max |f_ref| < 1e-12, with vectors of the
//   state's layout (locally relevant ghosts) and of MatrixFree's own;
// - strain energy and the largest von Mises stress where w >= 1/2 (value
//   and cell): relative difference < 1e-12;
// - damped, the viscous stresses change the force by 10% to 10 times;
// - the comparison itself detects a perturbation of 1e-6 max |f| at one
//   dof (so that it can fail).
// Run on two threads (MatrixFree's task scheme) and, in the mpirun=2
// variant, on two processes.
#include <perideal/fem/internal_force.h>
#include <perideal/fem/matrix_free_force.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>

#include "fem_test_mesh.h"
#include "tests.h"

#include <iostream>

using namespace dealii;
using namespace perideal;

namespace
{
  using perideal_tests::lambda;
  using perideal_tests::mu;
  using perideal_tests::rho;

  struct Setup : perideal_tests::FeTestMesh
  {
    explicit Setup(const unsigned int p)
      : FeTestMesh(p, [](parallel::distributed::Triangulation<3> &tria) {
        GridGenerator::subdivided_hyper_rectangle(tria,
                                                  {4, 3, 2},
                                                  Point<3>(0, 0, 0),
                                                  Point<3>(0.4, 0.3, 0.2));
        // Two levels of local refinement: hanging nodes on faces and edges
        // between levels 0-1 and 1-2.
        for (const double radius : {0.17, 0.09})
          perideal_tests::refine_where(tria, [&](const Point<3> &c) {
            return c.distance(Point<3>(0.12, 0.1, 0.08)) < radius;
          });
      })
    {}

    /** A smooth field a sin(k.X + phase_c) + b X_c^2 at the support
     * points, made to satisfy the constraints, with ghost values. */
    void
    interpolate(const double a, const double phase, FEM::VectorType &u) const
    {
      reinit(u);
      FeTestMesh::interpolate(
        [&](const Point<3> &X) {
          Tensor<1, 3> value;
          for (unsigned int c = 0; c < 3; ++c)
            value[c] =
              a *
              (std::sin(11. * X[0] - 7. * X[1] + 5. * X[2] + phase + 1.3 * c) +
               3. * X[c] * X[(c + 1) % 3]);
          return value;
        },
        u);
    }
  };

  /** max |a - b| / max |b| over the owned entries of all processes. */
  double
  relative_difference(const FEM::VectorType &a, const FEM::VectorType &b)
  {
    double diff = 0, scale = 0;
    for (unsigned int i = 0; i < b.locally_owned_size(); ++i)
      {
        diff =
          std::max(diff, std::abs(a.local_element(i) - b.local_element(i)));
        scale = std::max(scale, std::abs(b.local_element(i)));
      }
    return Utilities::MPI::max(diff, MPI_COMM_WORLD) /
           Utilities::MPI::max(scale, MPI_COMM_WORLD);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 2);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    perideal_tests::initlog();

  const FEM::WeightFunction blended = [](const Point<3> &X) {
    return 0.5 + 0.45 * std::sin(9. * X[0] + 4. * X[1] - 6. * X[2]);
  };
  // w = 1 beyond x = 0.2 (the cells there share stiffness matrices in the
  // cell loop), blended before.
  const FEM::WeightFunction partly_blended = [&](const Point<3> &X) {
    return X[0] > 0.2 ? 1. : blended(X);
  };
  bool perturbation_checked = false;

  for (const unsigned int p : {1u, 2u, 3u, 4u})
    {
      const Setup s(p);
      perideal_tests::check(Utilities::MPI::sum(s.constraints.n_constraints(),
                                                MPI_COMM_WORLD) > 0,
                            "mesh has hanging nodes p=" + std::to_string(p));
      for (const bool damped : {false, true})
        for (const bool partly : {false, true})
          {
            if (damped && p > 2)
              continue;
            // The shared stiffness matrices exist for Q1 and Q2 without
            // damping.
            if (partly && (damped || p > 2))
              continue;
            const FEM::WeightFunction &weight =
              partly ? partly_blended : blended;
            for (const auto law : {FEM::FEParameters::Law::linear_elastic,
                                   FEM::FEParameters::Law::st_venant_kirchhoff})
              {
                const std::string name =
                  std::string(law == FEM::FEParameters::Law::linear_elastic ?
                                " linear" :
                                " SVK") +
                  " p=" + std::to_string(p) + (damped ? " damped" : "") +
                  (partly ? " partly blended" : "");
                FEM::DampingParameters damping;
                if (damped)
                  {
                    damping.stiffness  = 2e-7;
                    damping.linear     = 0.06;
                    damping.quadratic  = 1.5;
                    damping.density    = rho;
                    damping.wave_speed = 6000;
                  }
                const FEM::ElasticLaw              elastic(law, lambda, mu);
                const FEM::InternalForce           reference(s.mapping,
                                                   s.dof_handler,
                                                   s.constraints,
                                                   elastic,
                                                   damping,
                                                   weight);
                const FEM::MatrixFreeInternalForce matrix_free(s.mapping,
                                                               s.dof_handler,
                                                               s.constraints,
                                                               elastic,
                                                               damping,
                                                               weight);
                // Damped: a smaller displacement, so that the viscous
                // stresses are a sizeable part of the force.
                FEM::VectorType u, v, f_ref, f_mf;
                s.interpolate(damped ? 1e-4 : 1e-2, 0.4, u);
                s.interpolate(50., 2.1, v);
                f_ref.reinit(u);
                f_mf.reinit(u);
                reference.compute(u, v, f_ref);
                matrix_free.compute(u, v, f_mf);
                const double e_f = relative_difference(f_mf, f_ref);

                // The same with vectors of MatrixFree's layout, used in
                // place.
                FEM::VectorType u_mf, v_mf, f_in_place;
                matrix_free.initialize_dof_vector(u_mf);
                matrix_free.initialize_dof_vector(v_mf);
                matrix_free.initialize_dof_vector(f_in_place);
                for (unsigned int i = 0; i < u.locally_owned_size(); ++i)
                  {
                    u_mf.local_element(i) = u.local_element(i);
                    v_mf.local_element(i) = v.local_element(i);
                  }
                matrix_free.compute(u_mf, v_mf, f_in_place);
                const double e_in_place =
                  relative_difference(f_in_place, f_ref);

                const double energy_ref = reference.strain_energy(u);
                const double e_energy =
                  std::abs(matrix_free.strain_energy(u) - energy_ref) /
                  energy_ref;
                const auto   vm_ref = reference.max_von_mises(u);
                const auto   vm_mf  = matrix_free.max_von_mises(u);
                const double e_vm =
                  Utilities::MPI::max(std::abs(vm_mf.first - vm_ref.first) /
                                        std::max(vm_ref.first, 1e-300),
                                      MPI_COMM_WORLD);
                const double e_place =
                  Utilities::MPI::max(vm_mf.second.distance(vm_ref.second),
                                      MPI_COMM_WORLD);
                std::cout << "force" << name << ": max |f_mf - f_ref| / max "
                          << "|f_ref| " << e_f << " (in place " << e_in_place
                          << "), energy " << e_energy << ", von Mises " << e_vm
                          << std::endl;
                perideal_tests::check(e_f < 1e-12, "force" + name);
                // Where w = 1 the linear law goes through the shared
                // matrices, where it varies through the points.
                const bool matrices =
                  partly && law == FEM::FEParameters::Law::linear_elastic;
                const unsigned int n_matrices =
                  Utilities::MPI::max(reference.n_stiffness_matrices(),
                                      MPI_COMM_WORLD);
                std::cout << "  stiffness matrices" << name << ": "
                          << n_matrices << std::endl;
                perideal_tests::check(matrices ? n_matrices > 0 :
                                                 n_matrices == 0,
                                      "stiffness matrices used" + name);
                perideal_tests::check(e_in_place < 1e-12,
                                      "force in MatrixFree's layout" + name);
                perideal_tests::check(e_energy < 1e-12, "strain energy" + name);
                perideal_tests::check(e_vm < 1e-12 && e_place < 1e-12,
                                      "max von Mises and its cell" + name);

                if (damped)
                  {
                    // The viscous part must be a sizeable part of what is
                    // compared.
                    const FEM::InternalForce undamped(s.mapping,
                                                      s.dof_handler,
                                                      s.constraints,
                                                      elastic,
                                                      FEM::DampingParameters(),
                                                      weight);
                    FEM::VectorType          f_elastic(u);
                    undamped.compute(u, v, f_elastic);
                    const double share = relative_difference(f_elastic, f_ref);
                    std::cout << "  viscous share of the force" << name << " "
                              << share << std::endl;
                    perideal_tests::check(share > 0.1 && share < 10,
                                          "damping is a sizeable part" + name);
                  }

                if (!perturbation_checked)
                  {
                    // The comparison must see a small error at one dof.
                    const double scale = f_ref.linfty_norm();
                    if (f_ref.locally_owned_size() > 0)
                      f_ref.local_element(f_ref.locally_owned_size() / 2) +=
                        1e-6 * scale;
                    const double e_perturbed = relative_difference(f_mf, f_ref);
                    perideal_tests::check(e_perturbed > 1e-12 &&
                                            e_perturbed < 2e-6,
                                          "comparison detects a 1e-6 error");
                    perturbation_checked = true;
                  }
              }
          }
    }
  return 0;
}
