#include <perideal/fem/element_stiffness.h>

#include <deal.II/base/exceptions.h>

#include <cstdint>
#include <cstring>
#include <map>

namespace perideal
{
  namespace FEM
  {
    namespace
    {
#if defined(__AVX512F__)
      constexpr unsigned int row_lanes = 8;
#elif defined(__AVX__)
      constexpr unsigned int row_lanes = 4;
#else
      constexpr unsigned int row_lanes = 2;
#endif
      /** Rows of a stored column: a multiple of every register width
       * used (the portable build also runs 4 rows per AVX2 register where
       * the processor has it). */
      constexpr unsigned int row_padding = row_lanes > 4 ? row_lanes : 4;

      /** Registers that hold sums while the columns stream past. */
      constexpr unsigned int block = 12;



      /** A GCC/Clang vector of @p lanes doubles. */
      template <unsigned int lanes>
      struct LaneType;
      template <>
      struct LaneType<2>
      {
        typedef double type __attribute__((vector_size(16)));
      };
      template <>
      struct LaneType<4>
      {
        typedef double type __attribute__((vector_size(32)));
      };
      template <>
      struct LaneType<8>
      {
        typedef double type __attribute__((vector_size(64)));
      };



      /**
       * Rows [first, first + count) of registers of y = -K x, with
       * @p lanes rows per register: the block's sums stay in registers,
       * each column's part of the block is one load per register.
       */
      template <unsigned int lanes,
                unsigned int nd,
                unsigned int n_vec,
                unsigned int first,
                unsigned int count>
      __attribute__((always_inline)) inline void
      minus_product_block(const double *K, const double *x, double *y)
      {
        using Lanes     = typename LaneType<lanes>::type;
        const Lanes *Kv = reinterpret_cast<const Lanes *>(K);
        Lanes        sum[count];
#pragma GCC unroll 16
        for (unsigned int b = 0; b < count; ++b)
          for (unsigned int l = 0; l < lanes; ++l)
            sum[b][l] = 0.;
        for (unsigned int j = 0; j < nd; ++j)
          {
            Lanes xj;
            for (unsigned int l = 0; l < lanes; ++l)
              xj[l] = x[j];
            const Lanes *column = Kv + j * n_vec + first;
#pragma GCC unroll 16
            for (unsigned int b = 0; b < count; ++b)
              sum[b] += column[b] * xj;
          }
#pragma GCC unroll 16
        for (unsigned int b = 0; b < count; ++b)
          for (unsigned int l = 0; l < lanes; ++l)
            y[(first + b) * lanes + l] = -sum[b][l];
      }



      /** y = -K x for nd x nd, block after block of registers. */
      template <unsigned int lanes, unsigned int nd, unsigned int first = 0>
      __attribute__((always_inline)) inline void
      minus_product_fixed(const double *K, const double *x, double *y)
      {
        constexpr unsigned int n_rows =
          (nd + row_padding - 1) / row_padding * row_padding;
        constexpr unsigned int n_vec = n_rows / lanes;
        constexpr unsigned int count =
          n_vec - first < block ? n_vec - first : block;
        minus_product_block<lanes, nd, n_vec, first, count>(K, x, y);
        if constexpr (first + count < n_vec)
          minus_product_fixed<lanes, nd, first + count>(K, x, y);
      }



      void
      minus_product_24(const double *K, const double *x, double *y)
      {
        minus_product_fixed<row_lanes, 24>(K, x, y);
      }

      void
      minus_product_81(const double *K, const double *x, double *y)
      {
        minus_product_fixed<row_lanes, 81>(K, x, y);
      }

#if !defined(__AVX__)
      // The same sums with 4 rows per AVX2 register, chosen at run time:
      // the binary stays portable. Without FMA the products and sums are
      // those of the SSE2 kernel, bit for bit.
      __attribute__((target("avx2"))) void
      minus_product_24_avx2(const double *K, const double *x, double *y)
      {
        minus_product_fixed<4, 24>(K, x, y);
      }

      __attribute__((target("avx2"))) void
      minus_product_81_avx2(const double *K, const double *x, double *y)
      {
        minus_product_fixed<4, 81>(K, x, y);
      }
#endif
    } // namespace



    void
    ElementStiffness::reinit(const unsigned int               n_cells,
                             const unsigned int               n_base,
                             const unsigned int               n_q,
                             const std::vector<unsigned int> &gradient_set,
                             const std::vector<double>       &gradient,
                             const std::vector<double>       &weighted_jxw,
                             const double                     lambda,
                             const double                     mu,
                             const unsigned int               min_cells)
    {
      n_dofs  = 3 * n_base;
      n_rows  = (n_dofs + row_padding - 1) / row_padding * row_padding;
      product = nullptr;
      if (n_dofs == 24)
        product = minus_product_24;
      else if (n_dofs == 81)
        product = minus_product_81;
      AssertThrow(product != nullptr,
                  dealii::ExcMessage("element stiffness matrices are built "
                                     "for Q1 and Q2 only"));
#if !defined(__AVX__)
      if (__builtin_cpu_supports("avx2"))
        {
          if (n_dofs == 24)
            product = minus_product_24_avx2;
          else if (n_dofs == 81)
            product = minus_product_81_avx2;
        }
#endif

      // The group of each cell: its table and the bits of its weighted
      // JxW (equal bits give equal matrices).
      std::map<std::vector<std::uint64_t>, unsigned int> group_of_key;
      std::vector<unsigned int>                          group(n_cells);
      std::vector<unsigned int>                          first_cell;
      std::vector<unsigned int>                          group_size;
      std::vector<std::uint64_t>                         key(n_q + 1);
      for (unsigned int c = 0; c < n_cells; ++c)
        {
          key[0] = gradient_set[c];
          std::memcpy(&key[1],
                      &weighted_jxw[static_cast<std::size_t>(c) * n_q],
                      n_q * sizeof(double));
          const auto inserted =
            group_of_key.emplace(key,
                                 static_cast<unsigned int>(group_size.size()));
          if (inserted.second)
            {
              first_cell.push_back(c);
              group_size.push_back(0);
            }
          group[c] = inserted.first->second;
          ++group_size[group[c]];
        }

      std::vector<unsigned int> matrix_of_group(group_size.size(), no_matrix);
      n_stored = 0;
      for (unsigned int g = 0; g < group_size.size(); ++g)
        if (group_size[g] >= min_cells)
          matrix_of_group[g] = n_stored++;
      const std::size_t size = static_cast<std::size_t>(n_dofs) * n_rows;
      matrices.resize_fast(n_stored * size);
      std::memset(matrices.data(), 0, matrices.size() * sizeof(double));

      // K_(3a+alpha)(3b+beta) = sum_q JxW_q [lambda g_a,alpha g_b,beta
      //   + mu (delta_alpha,beta g_a . g_b + g_a,beta g_b,alpha)],
      // stored by columns 3b+beta.
      for (unsigned int g = 0; g < group_size.size(); ++g)
        {
          if (matrix_of_group[g] == no_matrix)
            continue;
          const unsigned int c = first_cell[g];
          double            *K = &matrices[matrix_of_group[g] * size];
          const double      *table =
            &gradient[static_cast<std::size_t>(gradient_set[c]) * n_q * n_base *
                      3];
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const double jxw =
                weighted_jxw[static_cast<std::size_t>(c) * n_q + q];
              const double *gq = table + q * n_base * 3;
              for (unsigned int a = 0; a < n_base; ++a)
                for (unsigned int b = 0; b < n_base; ++b)
                  {
                    const double *ga = gq + 3 * a, *gb = gq + 3 * b;
                    const double  dot =
                      ga[0] * gb[0] + ga[1] * gb[1] + ga[2] * gb[2];
                    for (unsigned int alpha = 0; alpha < 3; ++alpha)
                      for (unsigned int beta = 0; beta < 3; ++beta)
                        K[(3 * b + beta) * n_rows + 3 * a + alpha] +=
                          jxw * (lambda * ga[alpha] * gb[beta] +
                                 mu * ((alpha == beta ? dot : 0.) +
                                       ga[beta] * gb[alpha]));
                  }
            }
        }

      matrix_of_cell.resize(n_cells);
      for (unsigned int c = 0; c < n_cells; ++c)
        matrix_of_cell[c] = matrix_of_group[group[c]];
    }



    void
    ElementStiffness::minus_product(const unsigned int m,
                                    const double      *x,
                                    double            *y) const
    {
      product(&matrices[static_cast<std::size_t>(m) * n_dofs * n_rows], x, y);
    }
  } // namespace FEM
} // namespace perideal
