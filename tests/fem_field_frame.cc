// The field frames of the finite element side (FEM::FieldFrameBuilder),
// checked against exact properties on a box mesh with hanging nodes (one
// cell refined), as a box and warped by a smooth map (no cell is then a
// parallelepiped: the Jacobians are recomputed at every lattice point),
// p = 1, 2, on one process and, in the mpirun=2 variant, on two:
// - the points are the support points of this process's cells, each
//   once, and every cell is split into p^3 hexahedra whose volumes
//   (exact for trilinear hexahedra: 2-point Gauss rule of det J) add up
//   to the volume of this process's cells;
// - for an affine displacement u = A X + b and velocity v = B X, both in
//   the finite element space on any of these cells, the frame holds u and
//   v at every point and the stress of grad u = A, written out here
//   (linear: lambda tr(eps) I + 2 mu eps; St. Venant-Kirchhoff:
//   F S F^T / det F), with its von Mises stress, to 1e-6 of its size
//   (the frame holds Float32 values, as written: 6e-8 of each value);
// - for a quadratic displacement on the box mesh with p = 2 (grad u is
//   exact in each cell and continuous, so its average over the cells
//   around a point is exact) the stress at every point is that of
//   grad u there;
// - the subdomain is the rank and alpha = 1 - w at the points;
// - the stress comparison detects a shear modulus 10% off.
#include <perideal/fem/field_frame.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>

#include "fem_test_mesh.h"
#include "tests.h"

#include <array>
#include <functional>
#include <iostream>
#include <set>

using namespace dealii;
using namespace perideal;

namespace
{
  using perideal_tests::lambda;
  using perideal_tests::mu;

  struct Setup : perideal_tests::FeTestMesh
  {
    FEM::VectorType       layout;
    std::vector<Point<3>> support_points;

    Setup(const unsigned int p, const bool warped)
      : FeTestMesh(p, [&](parallel::distributed::Triangulation<3> &tria) {
        GridGenerator::subdivided_hyper_rectangle(tria,
                                                  {3, 2, 2},
                                                  Point<3>(0, 0, 0),
                                                  Point<3>(0.3, 0.2, 0.2));
        if (warped)
          GridTools::transform(
            [](const Point<3> &X) {
              return Point<3>(X[0] + 0.02 * std::sin(20. * X[1] + 7. * X[2]),
                              X[1] + 0.015 * std::cos(15. * X[0] - 9. * X[2]),
                              X[2] + 0.01 * std::sin(25. * X[0] * X[1] + 3.));
            },
            tria);
        perideal_tests::refine_where(tria, [](const Point<3> &c) {
          return c[0] < 0.1 && c[1] < 0.1 && c[2] < 0.1;
        });
      })
    {
      reinit(layout);
      support_points.resize(layout.locally_owned_size() +
                            layout.get_partitioner()->n_ghost_indices());
      std::vector<types::global_dof_index> dofs(fe->n_dofs_per_cell());
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned() || cell->is_ghost())
          {
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              support_points[layout.get_partitioner()->global_to_local(
                dofs[i])] =
                mapping.transform_unit_to_real_cell(cell,
                                                    fe->unit_support_point(i));
          }
    }

    /** The nodal interpolation of @p f (component by component), made to
     * satisfy the constraints, with ghost values. */
    FEM::VectorType
    interpolate(const std::function<Tensor<1, 3>(const Point<3> &)> &f) const
    {
      FEM::VectorType u(layout);
      FeTestMesh::interpolate(f, u);
      return u;
    }
  };

  /** Volume of the trilinear hexahedron through @p x (VTK order). */
  double
  hexahedron_volume(const std::array<Point<3>, 8> &x)
  {
    // VTK order to the lexicographic corners of the unit cube.
    const unsigned int lex[8] = {0, 1, 3, 2, 4, 5, 7, 6};
    const double g[2] = {0.5 - 0.5 / std::sqrt(3.), 0.5 + 0.5 / std::sqrt(3.)};
    double       volume = 0;
    for (const double a : g)
      for (const double b : g)
        for (const double c : g)
          {
            const double xi[3] = {a, b, c};
            Tensor<2, 3> J;
            for (unsigned int v = 0; v < 8; ++v)
              for (unsigned int e = 0; e < 3; ++e)
                {
                  double dphi = 1;
                  for (unsigned int d = 0; d < 3; ++d)
                    {
                      const bool upper = (v >> d) & 1;
                      if (d == e)
                        dphi *= upper ? 1. : -1.;
                      else
                        dphi *= upper ? xi[d] : 1. - xi[d];
                    }
                  for (unsigned int c2 = 0; c2 < 3; ++c2)
                    J[c2][e] += x[lex[v]][c2] * dphi;
                }
            volume += determinant(J) / 8.;
          }
    return volume;
  }

  /** The Cauchy stress of grad u = @p H by the formulas, not the law. */
  SymmetricTensor<2, 3>
  exact_stress(const Tensor<2, 3> &H, const bool svk, const double shear)
  {
    const SymmetricTensor<2, 3> I = unit_symmetric_tensor<3>();
    if (!svk)
      {
        const SymmetricTensor<2, 3> eps = symmetrize(H);
        return lambda * trace(eps) * I + 2. * shear * eps;
      }
    const Tensor<2, 3>          F  = Tensor<2, 3>(I) + H;
    const SymmetricTensor<2, 3> Eg = 0.5 * (symmetrize(transpose(F) * F) - I);
    const SymmetricTensor<2, 3> S  = lambda * trace(Eg) * I + 2. * shear * Eg;
    return symmetrize(F * Tensor<2, 3>(S) * transpose(F)) / determinant(F);
  }

  double
  von_mises(const SymmetricTensor<2, 3> &s)
  {
    const SymmetricTensor<2, 3> dev = deviator(s);
    return std::sqrt(1.5 * (dev * dev));
  }

  /** Largest difference, over this process's points, between the frame's
   * stress and von Mises stress and those of grad u = @p H(x), relative
   * to the largest von Mises stress (all processes). */
  double
  stress_error(const TimeIntegration::FieldFrame                   &frame,
               const std::function<Tensor<2, 3>(const Point<3> &)> &H,
               const bool                                           svk,
               const double                                         shear)
  {
    // The columns by name: stress_ab holds sigma_ab.
    std::vector<std::array<unsigned int, 3>> columns;
    for (unsigned int c = 0; c < frame.names.size(); ++c)
      {
        const std::string &name = frame.names[c];
        if (name.size() == 9 && name.compare(0, 7, "stress_") == 0)
          columns.push_back({c,
                             static_cast<unsigned int>(name[7] - 'x'),
                             static_cast<unsigned int>(name[8] - 'x')});
      }
    AssertThrow(columns.size() == 6, ExcMessage("six stress columns"));
    double error = 0, scale = 0;
    for (std::size_t i = 0; i < frame.geometry->points.size(); ++i)
      {
        const SymmetricTensor<2, 3> s =
          exact_stress(H(frame.geometry->points[i]), svk, shear);
        for (const auto &[c, a, b] : columns)
          error = std::max(error, std::abs(frame.at(i, c) - s[a][b]));
        error = std::max(error, std::abs(frame.at(i, 12) - von_mises(s)));
        scale = std::max(scale, von_mises(s));
      }
    return Utilities::MPI::max(error, MPI_COMM_WORLD) /
           Utilities::MPI::max(scale, MPI_COMM_WORLD);
  }
} // namespace



int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int rank = Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
  if (rank == 0)
    perideal_tests::initlog();

  Tensor<2, 3> A, B;
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j)
      {
        A[i][j] = 1e-3 * (1 + i + 2 * j) * (i == j ? 2. : (i > j ? 1. : -0.7));
        B[i][j] = 30. * (2 + i - j);
      }
  const Tensor<1, 3>        b({1e-4, -2e-4, 3e-4});
  const FEM::WeightFunction weight = [](const Point<3> &X) {
    return 0.2 + 2. * X[0];
  };
  bool detection_checked = false;

  for (const bool warped : {false, true})
    for (const unsigned int p : {1u, 2u})
      {
        const std::string name =
          std::string(warped ? "warped" : "box") + ", p = " + std::to_string(p);
        const Setup                  s(p, warped);
        const FEM::FieldFrameBuilder builder(
          s.dof_handler, s.layout, s.support_points, weight, rank);
        const FEM::VectorType u =
          s.interpolate([&](const Point<3> &X) { return A * X + b; });
        const FEM::VectorType v =
          s.interpolate([&](const Point<3> &X) { return B * X; });

        // Geometry: the support points of this process's cells, each once,
        // and p^3 hexahedra per cell filling the cells.
        TimeIntegration::FieldFrame frame;
        const FEM::ElasticLaw linear(FEM::FEParameters::Law::linear_elastic,
                                     lambda,
                                     mu);
        builder.build(linear, u, v, frame);
        const TimeIntegration::FieldGeometry &geometry = *frame.geometry;
        std::set<types::global_dof_index>     nodes;
        std::vector<types::global_dof_index>  dofs(s.fe->n_dofs_per_cell());
        double                                cell_volume = 0, n_cells = 0;
        FEValues<3>                           fe_values(s.mapping,
                              *s.fe,
                              QGauss<3>(2),
                              update_JxW_values);
        for (const auto &cell : s.dof_handler.active_cell_iterators())
          if (cell->is_locally_owned())
            {
              cell->get_dof_indices(dofs);
              for (unsigned int i = 0; i < dofs.size(); ++i)
                if (s.fe->system_to_component_index(i).first == 0)
                  nodes.insert(dofs[i]);
              fe_values.reinit(cell);
              for (unsigned int q = 0; q < fe_values.n_quadrature_points; ++q)
                cell_volume += fe_values.JxW(q);
              ++n_cells;
            }
        double hex_volume = 0, smallest = 1e300;
        for (std::size_t c = 0; c < geometry.n_cells(); ++c)
          {
            std::array<Point<3>, 8> x;
            for (unsigned int k = 0; k < 8; ++k)
              x[k] = geometry.points[geometry.connectivity[8 * c + k]];
            const double volume = hexahedron_volume(x);
            hex_volume += volume;
            smallest = std::min(smallest, volume);
          }
        const bool geometry_ok =
          Utilities::MPI::min(geometry.points.size() == nodes.size() &&
                                  geometry.nodes_per_cell == 8 &&
                                  geometry.n_cells() == n_cells * p * p * p &&
                                  smallest > 0 &&
                                  std::abs(hex_volume - cell_volume) <
                                    1e-12 * cell_volume ?
                                1u :
                                0u,
                              MPI_COMM_WORLD) == 1;
        perideal_tests::check(geometry_ok,
                              name + ": the points are the support points, "
                                     "the hexahedra fill the cells");

        // u, v at the points; subdomain and alpha. Each to the rounding of
        // a Float32 (2^-24 of the value) and a little: relative errors.
        double u_error = 0, v_error = 0, other_error = 0;
        for (std::size_t i = 0; i < geometry.points.size(); ++i)
          {
            const Point<3> &X = geometry.points[i];
            for (unsigned int c = 0; c < 3; ++c)
              {
                const double u_exact = (A * X + b)[c], v_exact = (B * X)[c];
                // (an exact zero is held exactly: no division by it)
                u_error = std::max(u_error,
                                   std::abs(frame.at(i, c) - u_exact) /
                                     std::max(std::abs(u_exact), 1e-30));
                v_error = std::max(v_error,
                                   std::abs(frame.at(i, 3 + c) - v_exact) /
                                     std::max(std::abs(v_exact), 1e-30));
              }
            other_error =
              std::max({other_error,
                        std::abs(double(frame.at(i, 13)) - rank),
                        std::abs(frame.at(i, 14) - (1. - weight(X)))});
          }
        const bool values_ok =
          frame.names.size() == 15 && frame.names[13] == "subdomain" &&
          frame.names[14] == "alpha" && frame.n_points() == nodes.size() &&
          Utilities::MPI::max(u_error, MPI_COMM_WORLD) < 1e-7 &&
          Utilities::MPI::max(v_error, MPI_COMM_WORLD) < 1e-7 &&
          Utilities::MPI::max(other_error, MPI_COMM_WORLD) < 1e-7;
        perideal_tests::check(values_ok,
                              name + ": u, v, subdomain and alpha at the "
                                     "points");

        const auto affine = [&](const Point<3> &) { return A; };
        perideal_tests::check(stress_error(frame, affine, false, mu) < 1e-6,
                              name + ": affine u, linear stress");
        const FEM::ElasticLaw svk(FEM::FEParameters::Law::st_venant_kirchhoff,
                                  lambda,
                                  mu);
        TimeIntegration::FieldFrame frame_svk;
        builder.build(svk, u, v, frame_svk);
        perideal_tests::check(stress_error(frame_svk, affine, true, mu) < 1e-6,
                              name + ": affine u, St. Venant-Kirchhoff stress");
        if (!detection_checked)
          {
            detection_checked = true;
            perideal_tests::check(stress_error(frame, affine, false, 1.1 * mu) >
                                    1e-2,
                                  "a shear modulus 10% off is detected");
          }

        if (!warped && p == 2)
          {
            const double          a  = 0.05;
            const FEM::VectorType u2 = s.interpolate([&](const Point<3> &X) {
              return Tensor<1, 3>({a * X[0] * X[0] + a * X[1] * X[2],
                                   a * X[0] * X[1],
                                   -a * X[2] * X[2] + a * X[0] * X[2]});
            });
            const auto            gradient = [&](const Point<3> &X) {
              Tensor<2, 3> H;
              H[0][0] = 2 * a * X[0];
              H[0][1] = a * X[2];
              H[0][2] = a * X[1];
              H[1][0] = a * X[1];
              H[1][1] = a * X[0];
              H[2][0] = a * X[2];
              H[2][2] = -2 * a * X[2] + a * X[0];
              return H;
            };
            // The same builder and frame storage again: nothing of the
            // first frame may remain.
            builder.build(linear, u2, v, frame);
            perideal_tests::check(stress_error(frame, gradient, false, mu) <
                                    1e-6,
                                  name + ": quadratic u, stress at the points");
          }
      }
  return 0;
}
