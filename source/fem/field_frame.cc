#include <perideal/fem/field_frame.h>
#include <perideal/materials/stress_measures.h>

#include <deal.II/base/polynomial.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_tools.h>

#include <array>
#include <cmath>
#include <limits>

namespace perideal
{
  namespace FEM
  {
    namespace
    {
      /** The most lattice points a cell has: degree 4. */
      constexpr unsigned int max_lattice = 125;
    } // namespace



    FieldFrameBuilder::FieldFrameBuilder(
      const dealii::DoFHandler<3>         &dof_handler,
      const VectorType                    &layout,
      const std::vector<dealii::Point<3>> &support_points,
      const WeightFunction                &weight,
      const unsigned int                   rank)
      : support_points(&support_points)
      , geometry(std::make_shared<TimeIntegration::FieldGeometry>())
      , rank(rank)
    {
      const dealii::FiniteElement<3> &fe     = dof_handler.get_fe();
      const unsigned int              degree = fe.degree;
      n_1d                                   = degree + 1;
      const unsigned int n_lattice           = n_1d * n_1d * n_1d;
      AssertThrow(fe.n_components() == 3 &&
                    fe.base_element(0).n_dofs_per_cell() == n_lattice &&
                    n_lattice <= max_lattice,
                  dealii::ExcMessage("FieldFrameBuilder expects "
                                     "FESystem(FE_Q(p), 3), p <= 4"));

      // FE_Q's support points along an edge: the Gauss-Lobatto points.
      const dealii::QGaussLobatto<1> lattice(n_1d);
      const auto basis = dealii::Polynomials::generate_complete_Lagrange_basis(
        lattice.get_points());
      derivative.resize(n_1d * n_1d);
      std::vector<double> value_and_derivative(2);
      for (unsigned int a = 0; a < n_1d; ++a)
        for (unsigned int m = 0; m < n_1d; ++m)
          {
            basis[m].value(lattice.point(a)[0], value_and_derivative);
            derivative[a * n_1d + m] = value_and_derivative[1];
          }

      const std::vector<unsigned int> hierarchic =
        dealii::FETools::lexicographic_to_hierarchic_numbering<3>(degree);
      const auto                &partitioner = layout.get_partitioner();
      std::vector<std::uint32_t> point_of_dof(
        partitioner->locally_owned_size() + partitioner->n_ghost_indices(),
        std::numeric_limits<std::uint32_t>::max());
      std::vector<dealii::types::global_dof_index> dofs(fe.n_dofs_per_cell());
      std::vector<dealii::Point<3>>               &points = geometry->points;
      std::vector<std::uint32_t> &connectivity = geometry->connectivity;
      geometry->nodes_per_cell                 = 8;
      // Sized once: the arrays below grow cell by cell.
      std::size_t n_cells = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        n_cells += cell->is_locally_owned();
      cell_points.reserve(n_cells * n_lattice);
      cell_dofs.reserve(3 * n_cells * n_lattice);
      cell_is_affine.reserve(n_cells);
      cell_inverse_jacobian.reserve(n_cells);
      connectivity.reserve(8 * n_cells * degree * degree * degree);
      points.reserve(point_of_dof.size() / 3);
      // Whether the cell whose lattice entries start at @p first is a
      // parallelepiped, and then its inverse Jacobian.
      const auto note_jacobian = [this](const std::size_t first) {
        const dealii::Tensor<2, 3> J0       = jacobian_at(first, 0);
        bool                       constant = false;
        with_lattice_size([&](const auto N) {
          constant = is_parallelepiped<decltype(N)::value>(first, J0);
        });
        cell_is_affine.push_back(constant);
        cell_inverse_jacobian.push_back(constant ? dealii::invert(J0) :
                                                   dealii::Tensor<2, 3>());
      };
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_indices(dofs);
            const std::size_t first_point = cell_points.size();
            for (unsigned int q = 0; q < n_lattice; ++q)
              {
                std::array<std::uint32_t, 3> local;
                for (unsigned int c = 0; c < 3; ++c)
                  local[c] = partitioner->global_to_local(
                    dofs[fe.component_to_system_index(c, hierarchic[q])]);
                std::uint32_t &point = point_of_dof[local[0]];
                if (point == std::numeric_limits<std::uint32_t>::max())
                  {
                    point = points.size();
                    points.push_back(support_points[local[0]]);
                  }
                cell_points.push_back(point);
                cell_dofs.insert(cell_dofs.end(), local.begin(), local.end());
              }

            note_jacobian(first_point);

            // The degree^3 hexahedra between the lattice points, VTK order.
            const std::uint32_t *p  = &cell_points[first_point];
            auto                 at = [&](const unsigned int i,
                          const unsigned int j,
                          const unsigned int k) {
              return p[i + n_1d * (j + n_1d * k)];
            };
            for (unsigned int k = 0; k < degree; ++k)
              for (unsigned int j = 0; j < degree; ++j)
                for (unsigned int i = 0; i < degree; ++i)
                  connectivity.insert(connectivity.end(),
                                      {at(i, j, k),
                                       at(i + 1, j, k),
                                       at(i + 1, j + 1, k),
                                       at(i, j + 1, k),
                                       at(i, j, k + 1),
                                       at(i + 1, j, k + 1),
                                       at(i + 1, j + 1, k + 1),
                                       at(i, j + 1, k + 1)});
          }
      // The ghost cells around this process's points: their lattice
      // entries (no point or hexahedron of their own), for the stress
      // average at points on the interface.
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_ghost())
          {
            cell->get_dof_indices(dofs);
            std::array<std::uint32_t, max_lattice> here;
            bool                                   shares = false;
            for (unsigned int q = 0; q < n_lattice; ++q)
              {
                here[q] = point_of_dof[partitioner->global_to_local(
                  dofs[fe.component_to_system_index(0, hierarchic[q])])];
                shares  = shares || here[q] != no_point;
              }
            if (!shares)
              continue;
            const std::size_t first_point = cell_points.size();
            for (unsigned int q = 0; q < n_lattice; ++q)
              {
                cell_points.push_back(here[q]);
                for (unsigned int c = 0; c < 3; ++c)
                  cell_dofs.push_back(partitioner->global_to_local(
                    dofs[fe.component_to_system_index(c, hierarchic[q])]));
              }
            note_jacobian(first_point);
          }
      // Per point, its (cell, lattice point) entries in the order of the
      // cells.
      point_offset.assign(points.size() + 1, 0);
      for (const std::uint32_t point : cell_points)
        if (point != no_point)
          ++point_offset[point + 1];
      for (std::size_t i = 0; i < points.size(); ++i)
        point_offset[i + 1] += point_offset[i];
      point_entries.resize(point_offset.back());
      {
        std::vector<std::uint32_t> next(point_offset.begin(),
                                        point_offset.end() - 1);
        for (std::size_t e = 0; e < cell_points.size(); ++e)
          if (cell_points[e] != no_point)
            point_entries[next[cell_points[e]]++] = e;
      }
      with_alpha = static_cast<bool>(weight);
      if (weight)
        {
          alpha.resize(points.size());
          for (std::size_t i = 0; i < points.size(); ++i)
            alpha[i] = 1. - weight(points[i]);
        }
    }



    template <unsigned int N>
    bool
    FieldFrameBuilder::is_parallelepiped(const std::size_t           first,
                                         const dealii::Tensor<2, 3> &J0) const
    {
      // The same Jacobian at every lattice point (squared norms: no root
      // per point).
      const double limit = 1e-24 * J0.norm_square();
      for (unsigned int q = 1; q < N * N * N; ++q)
        if ((jacobian_at<N>(first, q) - J0).norm_square() > limit)
          return false;
      return true;
    }



    void
    FieldFrameBuilder::build(const ElasticLaw            &law,
                             const VectorType            &u,
                             const VectorType            &v,
                             TimeIntegration::FieldFrame &frame) const
    {
      frame.geometry                 = geometry;
      std::vector<std::string> names = {"displacement_x",
                                        "displacement_y",
                                        "displacement_z",
                                        "velocity_x",
                                        "velocity_y",
                                        "velocity_z",
                                        "stress_xx",
                                        "stress_xy",
                                        "stress_xz",
                                        "stress_yy",
                                        "stress_yz",
                                        "stress_zz",
                                        "von_mises",
                                        "subdomain"};
      // Every process declares the same columns: the HDF5 datasets are
      // created collectively.
      if (with_alpha)
        names.push_back("alpha");
      frame.set_columns(names, geometry->points.size());

      with_lattice_size(
        [&](const auto N) { fill<decltype(N)::value>(law, u, v, frame); });
    }



    template <unsigned int N>
    void
    FieldFrameBuilder::fill(const ElasticLaw            &law,
                            const VectorType            &u,
                            const VectorType            &v,
                            TimeIntegration::FieldFrame &frame) const
    {
      // Point by point: the values, and the stress averaged over the cells
      // around the point (in the order of the cells: the same sums on any
      // number of threads). The stress at a (cell, lattice point) entry
      // needs grad u there only, from the lattice lines through it.
      constexpr unsigned int n_lattice = N * N * N;
      const bool linear = law.get_law() == FEParameters::Law::linear_elastic;
      frame.fill_rows([&](const std::size_t i, double *out) {
        // The point's dofs, as its first cell lists them.
        const std::uint32_t *l =
          &cell_dofs[std::size_t(point_entries[point_offset[i]]) * 3];
        for (unsigned int c = 0; c < 3; ++c)
          {
            out[c]     = u.local_element(l[c]);
            out[3 + c] = v.local_element(l[c]);
          }
        // The linear law's stress is linear in grad u: the stress of the
        // mean grad u is the mean stress, one evaluation per point.
        dealii::Tensor<2, 3>          H_sum;
        dealii::SymmetricTensor<2, 3> stress_sum;
        for (std::uint32_t j = point_offset[i]; j < point_offset[i + 1]; ++j)
          {
            const std::uint32_t entry = point_entries[j];
            const unsigned int  cell  = entry / n_lattice;
            const unsigned int  q     = entry % n_lattice;
            const std::size_t   first = std::size_t(cell) * n_lattice;
            // grad u = (du/dxi) (dx/dxi)^-1
            const dealii::Tensor<2, 3> du = reference_derivative_at<N>(
              q, [&](const unsigned int point, const unsigned int c) {
                return u.local_element(cell_dofs[(first + point) * 3 + c]);
              });
            const dealii::Tensor<2, 3> H =
              du * (cell_is_affine[cell] ?
                      cell_inverse_jacobian[cell] :
                      dealii::invert(jacobian_at<N>(first, q)));
            if (linear)
              H_sum += H;
            else
              stress_sum += law.cauchy_stress(H);
          }
        const double n_around = point_offset[i + 1] - point_offset[i];
        const dealii::SymmetricTensor<2, 3> s =
          linear ? law.cauchy_stress(H_sum / n_around) : stress_sum / n_around;
        for (unsigned int k = 0; k < 6; ++k)
          out[6 + k] = s[TimeIntegration::tensor_entries[k][0]]
                        [TimeIntegration::tensor_entries[k][1]];
        out[12] = Materials::von_mises_stress(s);
        out[13] = rank;
        if (with_alpha)
          out[14] = alpha[i];
      });
    }
  } // namespace FEM
} // namespace perideal
