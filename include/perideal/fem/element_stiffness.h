#ifndef perideal_fem_element_stiffness_h
#define perideal_fem_element_stiffness_h

#include <deal.II/base/aligned_vector.h>

#include <cstddef>
#include <vector>

namespace perideal
{
  namespace FEM
  {
    /**
     * The element stiffness matrices of the linear elastic law,
     * K_ij = int w grad(phi_i) : C : grad(phi_j) dV, for the cells that
     * share one: cells with the same gradient table and the same weighted
     * JxW at every point, to the bit (the cells of a box mesh on one
     * refinement level, outside a coupling's overlap). Without damping
     * the internal force of such a cell is f = -K u, one dense product
     * instead of a gradient and a stress at each point.
     *
     * The product runs down the columns of K with several rows per SIMD
     * register (a GCC/Clang vector type: 2 doubles in the portable build,
     * 4 where the processor has AVX2, chosen at run time, and 4 or 8 with
     * PERIDEAL_NATIVE on AVX or AVX-512): Debian's deal.II is built
     * without vectorisation, and this gives the lanes back to the linear
     * kernel. Every row sums K_ij u_j over j in order from zero, so
     * the result does not depend on the register width.
     */
    class ElementStiffness
    {
    public:
      /** Matrix index of a cell that has no shared matrix. */
      static constexpr unsigned int no_matrix = static_cast<unsigned int>(-1);

      /**
       * Groups the @p n_cells cells by gradient table (@p gradient_set,
       * tables in @p gradient as [((t * n_q + q) * n_base + a) * 3 + d])
       * and weighted JxW (@p weighted_jxw, [c * n_q + q]), and computes a
       * matrix for every group of at least @p min_cells cells (a matrix
       * for fewer would not pay for its memory: 4.6 kB for Q1, 53 kB for
       * Q2).
       */
      void
      reinit(const unsigned int               n_cells,
             const unsigned int               n_base,
             const unsigned int               n_q,
             const std::vector<unsigned int> &gradient_set,
             const std::vector<double>       &gradient,
             const std::vector<double>       &weighted_jxw,
             const double                     lambda,
             const double                     mu,
             const unsigned int               min_cells = 4);

      /** The matrix of cell @p c, or no_matrix. */
      unsigned int
      matrix(const unsigned int c) const
      {
        return matrix_of_cell[c];
      }

      /** Number of shared matrices. */
      unsigned int
      n_matrices() const
      {
        return n_stored;
      }

      /** Rows of a stored column (3 n_base, padded to whole registers):
       * the length of the result of minus_product(). */
      unsigned int
      n_padded_rows() const
      {
        return n_rows;
      }

      /** y = -K x with matrix @p m: x holds 3 n_base entries, y
       * n_padded_rows() (the padding rows are zero) and is aligned to 64
       * bytes. */
      void
      minus_product(const unsigned int m, const double *x, double *y) const;

    private:
      unsigned int n_dofs = 0, n_rows = 0, n_stored = 0;
      /** The fixed-size product for n_dofs (Q1, Q2), for this processor. */
      void (*product)(const double *, const double *, double *) = nullptr;
      /** K of matrix m by columns: [(m * n_dofs + j) * n_rows + i]. */
      dealii::AlignedVector<double> matrices;
      std::vector<unsigned int>     matrix_of_cell;
    };
  } // namespace FEM
} // namespace perideal

#endif
