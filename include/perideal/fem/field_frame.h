#ifndef perideal_fem_field_frame_h
#define perideal_fem_field_frame_h

#include <perideal/fem/internal_force.h>
#include <perideal/time_integration/region.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

namespace perideal
{
  namespace FEM
  {
    /**
     * The field frames of the finite element side, built from the dof
     * values without a DataOut: the points are the support points of the
     * dofs of this process's cells, each once, and every cell is split at
     * them into p^3 hexahedra (FE_Q's support points are the Gauss-Lobatto
     * lattice of the cell, so a dof value is the field's value there).
     * Displacement and velocity are the dof values; the Cauchy stress and
     * von Mises stress at a point come from grad u in each cell around it,
     * averaged over those cells (grad u jumps between cells), the ghost
     * cells included: a point on the interface of two processes has the
     * same stress in both their frames as on one process; the subdomain
     * is this process's rank; alpha = 1 - w at the point in a coupling.
     *
     * The lattice, the points, the hexahedra and the inverse Jacobian of
     * every parallelepiped cell are found once, at construction. A frame
     * is one pass over the points, on the threads: at each (cell, lattice
     * point) around a point, grad u comes from the one-dimensional
     * derivative matrix of the Lagrange basis applied along the cell's
     * lattice lines through it, to u (and, in a cell that is not a
     * parallelepiped, to the support points for the Jacobian: the
     * isoparametric map, exact for the trilinear mapping).
     */
    class FieldFrameBuilder
    {
    public:
      /**
       * @p support_points: the reference position of every dof in the
       * local layout of @p layout (owned dofs, then ghosts), whose
       * partitioner also numbers the dofs of the cells. @p weight may be
       * empty (no alpha).
       */
      FieldFrameBuilder(const dealii::DoFHandler<3>         &dof_handler,
                        const VectorType                    &layout,
                        const std::vector<dealii::Point<3>> &support_points,
                        const WeightFunction                &weight,
                        const unsigned int                   rank);

      /** The frame of @p u and @p v (layout of the constructor, ghost
       * values set, hanging-node constraints satisfied) with stresses
       * from @p law into @p frame, reusing its storage. */
      void
      build(const ElasticLaw            &law,
            const VectorType            &u,
            const VectorType            &v,
            TimeIntegration::FieldFrame &frame) const;

    private:
      /** @p f(std::integral_constant<unsigned int, N>()) with N = n_1d
       * (2 to 5): the lattice size as a compile-time constant. */
      template <typename Function>
      void
      with_lattice_size(const Function &f) const
      {
        switch (n_1d)
          {
            case 2:
              f(std::integral_constant<unsigned int, 2>());
              break;
            case 3:
              f(std::integral_constant<unsigned int, 3>());
              break;
            case 4:
              f(std::integral_constant<unsigned int, 4>());
              break;
            default:
              f(std::integral_constant<unsigned int, 5>());
          }
      }

      /** The frame's values with @p N = n_1d known at compile time (the
       * lattice's divisions and loops are then constants: a frame took a
       * fifth less time than with them at run time). */
      template <unsigned int N>
      void
      fill(const ElasticLaw            &law,
           const VectorType            &u,
           const VectorType            &v,
           TimeIntegration::FieldFrame &frame) const;

      /** Whether the cell whose lattice points start at
       * cell_points[@p first] has the Jacobian @p J0 (its value at lattice
       * point 0) at every lattice point, to 1e-12 of its norm (@p N =
       * n_1d): a parallelepiped. */
      template <unsigned int N>
      bool
      is_parallelepiped(const std::size_t           first,
                        const dealii::Tensor<2, 3> &J0) const;

      /** d(value_c)/d(xi_e) at lattice point @p q alone, as [c][e], of the
       * 3-component field whose component c at lattice point p is
       * value(p, c), from the lattice lines through q. @p N: n_1d, or 0
       * for the run-time value. */
      template <unsigned int N, typename Value>
      dealii::Tensor<2, 3>
      reference_derivative_at(const unsigned int q, const Value &value) const
      {
        const unsigned int   n          = N > 0 ? N : n_1d;
        const unsigned int   strides[3] = {1, n, n * n};
        const unsigned int   index[3]   = {q % n, (q / n) % n, q / (n * n)};
        dealii::Tensor<2, 3> d;
        for (unsigned int e = 0; e < 3; ++e)
          {
            // The lattice line through q along direction e.
            const unsigned int start = q - index[e] * strides[e];
            const double      *D     = &derivative[index[e] * n];
            for (unsigned int c = 0; c < 3; ++c)
              {
                double sum = 0;
                for (unsigned int m = 0; m < n; ++m)
                  sum += D[m] * value(start + m * strides[e], c);
                d[c][e] = sum;
              }
          }
        return d;
      }

      /** The Jacobian dx/dxi at lattice point @p q of the cell whose
       * lattice points start at cell_points[@p first] (the isoparametric
       * map through the support points; @p N as above). */
      template <unsigned int N = 0>
      dealii::Tensor<2, 3>
      jacobian_at(const std::size_t first, const unsigned int q) const
      {
        return reference_derivative_at<N>(
          q, [&](const unsigned int point, const unsigned int c) {
            return (*support_points)[cell_dofs[(first + point) * 3]][c];
          });
      }

      /** Points per direction of a cell's lattice, p + 1. */
      unsigned int n_1d = 0;
      /** derivative[a * n_1d + m]: derivative of the m-th 1D Lagrange
       * polynomial at the a-th support point. */
      std::vector<double> derivative;
      /** Per owned cell and lattice point (lexicographic), the local
       * indices of the x, y, z dofs there. */
      std::vector<std::uint32_t> cell_dofs;
      /** Per cell (the owned ones, then the ghost cells that share a
       * point with them) and lattice point, its point in the frame, or
       * no_point for a ghost cell's lattice point beyond this process's
       * cells. */
      std::vector<std::uint32_t>     cell_points;
      static constexpr std::uint32_t no_point =
        std::numeric_limits<std::uint32_t>::max();
      /** The reference positions of the dofs (the constructor's; the
       * region keeps them). */
      const std::vector<dealii::Point<3>> *support_points;
      /** Per frame point i, its entries (cell * lattice points + lattice
       * point) point_entries[point_offset[i]] to point_entries[point_offset[i
       * + 1]] - 1, in the order of the cells. */
      std::vector<std::uint32_t> point_offset, point_entries;
      /** Per owned cell, whether its Jacobian dx/dxi is the same at every
       * lattice point (a parallelepiped), and then its inverse; the other
       * cells' Jacobians are recomputed in each frame. */
      std::vector<std::uint8_t>         cell_is_affine;
      std::vector<dealii::Tensor<2, 3>> cell_inverse_jacobian;
      /** The points (support points) and the hexahedra of all frames. */
      std::shared_ptr<TimeIntegration::FieldGeometry> geometry;
      /** Whether the frames hold alpha (a coupling): the same on every
       * process, also on one that holds no point. */
      bool with_alpha = false;
      /** Per frame point, alpha (empty without a weight). */
      std::vector<double> alpha;
      unsigned int        rank;
    };
  } // namespace FEM
} // namespace perideal

#endif
