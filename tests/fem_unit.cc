// Unit tests of the finite element building blocks on a small distributed
// mesh with hanging nodes (one cell of a 3 x 2 x 2 box refined once):
// - the lumped mass of each component sums to the body's mass rho V
//   (exact property: the shape functions of a component sum to one, and
//   the hanging-node weights of each constraint sum to one), p = 1, 2;
// - for an affine displacement the stress is constant, so the internal
//   force -int grad(phi_i) : P is, by the divergence theorem, minus the
//   consistent traction int_{boundary} phi_i P N dA: zero at interior
//   nodes, the consistent nodal traction at boundary nodes (linear and
//   St. Venant-Kirchhoff laws, p = 1, 2);
// - a rigid rotation by 90 degrees has zero Green strain, so the St.
//   Venant-Kirchhoff force vanishes (while the small-strain law gives a
//   spurious force, which is why the option exists).
#include <perideal/fem/internal_force.h>
#include <perideal/fem/lumped_mass.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>

#include "fem_test_mesh.h"
#include "tests.h"

#include <iostream>

using namespace dealii;
using namespace perideal;

namespace
{
  using perideal_tests::E;
  using perideal_tests::lambda;
  using perideal_tests::mu;
  using perideal_tests::rho;

  struct Setup : perideal_tests::FeTestMesh
  {
    explicit Setup(const unsigned int p)
      : FeTestMesh(p, [](parallel::distributed::Triangulation<3> &tria) {
        GridGenerator::subdivided_hyper_rectangle(tria,
                                                  {3, 2, 2},
                                                  Point<3>(0, 0, 0),
                                                  Point<3>(0.3, 0.1, 0.15));
        perideal_tests::refine_where(tria, [](const Point<3> &c) {
          return c[0] < 0.1 && c[1] < 0.05 && c[2] < 0.075;
        });
      })
    {}

    /** Nodal interpolation of u(X) = A X. */
    void
    interpolate(const Tensor<2, 3> &A, FEM::VectorType &u) const
    {
      FeTestMesh::interpolate([&](const Point<3> &X) { return A * X; }, u);
    }

    /** Consistent nodal traction int phi_i (P N)_c dA over the boundary. */
    void
    consistent_traction(const Tensor<2, 3> &P, FEM::VectorType &t) const
    {
      const QGauss<2>                      quadrature(fe->degree + 1);
      FEFaceValues<3>                      fe_face(mapping,
                              *fe,
                              quadrature,
                              update_values | update_normal_vectors |
                                update_JxW_values);
      std::vector<types::global_dof_index> dofs(fe->n_dofs_per_cell());
      Vector<double>                       cell_t(fe->n_dofs_per_cell());
      t = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                fe_face.reinit(cell, f);
                cell_t = 0;
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                  {
                    const Tensor<1, 3> traction = P * fe_face.normal_vector(q);
                    for (unsigned int i = 0; i < dofs.size(); ++i)
                      cell_t[i] +=
                        fe_face.shape_value(i, q) *
                        traction[fe->system_to_component_index(i).first] *
                        fe_face.JxW(q);
                  }
                cell->get_dof_indices(dofs);
                constraints.distribute_local_to_global(cell_t, dofs, t);
              }
      t.compress(VectorOperation::add);
    }

    /** Whether each owned dof lies on the boundary. */
    std::vector<bool>
    boundary_dofs() const
    {
      std::vector<bool>                    on(owned.n_elements(), false);
      std::vector<types::global_dof_index> dofs(fe->n_dofs_per_cell());
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() || cell->is_ghost())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary())
              {
                cell->get_dof_indices(dofs);
                for (unsigned int i = 0; i < dofs.size(); ++i)
                  if (fe->has_support_on_face(i, f) &&
                      owned.is_element(dofs[i]))
                    on[owned.index_within_set(dofs[i])] = true;
              }
      return on;
    }
  };

  double
  max_abs(const std::vector<double> &x)
  {
    double m = 0;
    for (const double v : x)
      m = std::max(m, std::abs(v));
    return Utilities::MPI::max(m, MPI_COMM_WORLD);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  if (Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    perideal_tests::initlog();
  const double volume = 0.3 * 0.1 * 0.15;

  for (const unsigned int p : {1u, 2u})
    {
      const std::string tag = " p=" + std::to_string(p);
      Setup             s(p);

      // Lumped mass.
      FEM::VectorType mass;
      s.reinit(mass);
      FEM::compute_lumped_mass(
        s.mapping, s.dof_handler, s.constraints, rho, mass);
      double total = 0, minimum = 1e300;
      for (const auto i : s.owned)
        if (!s.constraints.is_constrained(i))
          {
            total += mass(i);
            minimum = std::min(minimum, mass(i));
          }
      total          = Utilities::MPI::sum(total, MPI_COMM_WORLD) / 3.;
      minimum        = Utilities::MPI::min(minimum, MPI_COMM_WORLD);
      const double e = std::abs(total - rho * volume) / (rho * volume);
      std::cout << "lumped mass" << tag << ": relative error " << e
                << ", hanging-node constraints "
                << s.constraints.n_constraints() << std::endl;
      perideal_tests::check(e < 1e-12, "lumped mass sums to rho V" + tag);
      perideal_tests::check(minimum > 0, "lumped mass positive" + tag);
      perideal_tests::check(s.constraints.n_constraints() > 0,
                            "mesh has hanging nodes" + tag);

      // Affine displacement: f + consistent traction = 0.
      Tensor<2, 3> H;
      H[0][0] = 1e-3, H[0][1] = 2e-4, H[0][2] = -3e-4;
      H[1][0] = -1e-4, H[1][1] = -4e-4, H[1][2] = 5e-4;
      H[2][0] = 2.5e-4, H[2][1] = 1e-4, H[2][2] = 7e-4;
      const std::vector<bool> on_boundary = s.boundary_dofs();
      for (const auto law : {FEM::FEParameters::Law::linear_elastic,
                             FEM::FEParameters::Law::st_venant_kirchhoff})
        {
          const std::string name =
            (law == FEM::FEParameters::Law::linear_elastic ? " linear" :
                                                             " SVK") +
            tag;
          const FEM::ElasticLaw    elastic(law, lambda, mu);
          const FEM::InternalForce internal(s.mapping,
                                            s.dof_handler,
                                            s.constraints,
                                            elastic);
          FEM::VectorType          u, f, t;
          s.reinit(u);
          s.reinit(f);
          s.reinit(t);
          s.interpolate(H, u);
          internal.compute(u, u, f);
          s.consistent_traction(elastic.first_piola(H), t);
          std::vector<double> interior, residual, traction;
          for (const auto i : s.owned)
            if (!s.constraints.is_constrained(i))
              {
                const unsigned int k = s.owned.index_within_set(i);
                (on_boundary[k] ? residual : interior).push_back(f(i));
                if (on_boundary[k])
                  {
                    residual.back() += t(i);
                    traction.push_back(t(i));
                  }
              }
          const double scale = max_abs(traction);
          const double e_in  = max_abs(interior) / scale;
          const double e_bd  = max_abs(residual) / scale;
          std::cout << "affine" << name << ": max interior force / max "
                    << "traction " << e_in << ", max boundary mismatch " << e_bd
                    << std::endl;
          perideal_tests::check(e_in < 1e-10,
                                "affine: interior force vanishes" + name);
          perideal_tests::check(
            e_bd < 1e-10,
            "affine: boundary force is consistent traction" + name);
        }

      // Rigid rotation by 90 degrees about z: u = (R - I) X.
      Tensor<2, 3> R_minus_I;
      R_minus_I[0][0] = -1, R_minus_I[0][1] = -1;
      R_minus_I[1][0] = 1, R_minus_I[1][1] = -1;
      for (const auto law : {FEM::FEParameters::Law::st_venant_kirchhoff,
                             FEM::FEParameters::Law::linear_elastic})
        {
          const FEM::ElasticLaw    elastic(law, lambda, mu);
          const FEM::InternalForce internal(s.mapping,
                                            s.dof_handler,
                                            s.constraints,
                                            elastic);
          FEM::VectorType          u, f;
          s.reinit(u);
          s.reinit(f);
          s.interpolate(R_minus_I, u);
          internal.compute(u, u, f);
          // Force scale of a unit strain: E times a face area.
          const double scale = E * 0.1 * 0.15;
          const double e     = f.linfty_norm() / scale;
          if (law == FEM::FEParameters::Law::st_venant_kirchhoff)
            {
              std::cout << "rotation 90 deg SVK" << tag
                        << ": max force / (E A) " << e << std::endl;
              perideal_tests::check(e < 1e-12,
                                    "rigid rotation: zero force (SVK)" + tag);
            }
          else
            perideal_tests::check(
              e > 1e-3, "rigid rotation: linear law is not objective" + tag);
        }
    }
  return 0;
}
