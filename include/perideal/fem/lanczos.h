#ifndef perideal_fem_lanczos_h
#define perideal_fem_lanczos_h

#include <mpi.h>

#include <functional>
#include <vector>

namespace perideal
{
  namespace FEM
  {
    /** The largest eigenvalue of a symmetric operator found by
     * largest_eigenvalue(). */
    struct EigenvalueEstimate
    {
      /** The largest Ritz value: a lower bound of the largest eigenvalue. */
      double ritz_value = 0;
      /** |A y - theta y| of its Ritz vector y (|y| = 1): some eigenvalue
       * lies within this distance of ritz_value. */
      double residual = 0;
      /** Operator applications spent. */
      unsigned int iterations = 0;
      /** Whether the residual fell below the requested fraction. */
      bool converged = false;

      /** ritz_value + residual: the estimate to use for a stable step, on
       * the safe side of the eigenvalue the Ritz value approximates. */
      double
      upper() const
      {
        return ritz_value + residual;
      }
    };

    /**
     * The largest eigenvalue of the symmetric positive semi-definite
     * operator @p apply (w = A v on this process's entries of distributed
     * vectors, collective) by the Lanczos process from @p start.
     *
     * Lanczos builds the tridiagonal T_k = Q^T A Q of the Krylov space
     * span{v, Av, ..., A^(k-1) v}; its largest eigenvalue theta approaches
     * lambda_max from below, much faster than the power iteration's
     * Rayleigh quotient, and beta_k |s_k| (s the eigenvector of T_k, beta_k
     * the next off-diagonal) is the residual of the Ritz vector. The
     * process stops when that residual is at most @p relative_tolerance
     * times theta, or after @p max_iterations applications. Three vectors
     * are kept, without reorthogonalisation: lost orthogonality only
     * repeats converged Ritz values, which does not move the largest one.
     * Every process returns the same figures; a zero @p start (on every
     * process) gives 0, converged, after no iteration.
     */
    EigenvalueEstimate
    largest_eigenvalue(const std::function<void(const std::vector<double> &,
                                                std::vector<double> &)> &apply,
                       const std::vector<double>                        &start,
                       MPI_Comm                                          comm,
                       double       relative_tolerance,
                       unsigned int max_iterations);
  } // namespace FEM
} // namespace perideal

#endif
