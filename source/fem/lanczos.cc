#include <perideal/fem/lanczos.h>

#include <deal.II/base/mpi.h>
#include <deal.II/lac/lapack_templates.h>

#include <cmath>
#include <stdexcept>

namespace perideal
{
  namespace FEM
  {
    namespace
    {
      /** The largest eigenvalue of the symmetric tridiagonal matrix with
       * diagonal @p alpha and off-diagonal @p beta, and the last component
       * of its unit eigenvector (LAPACK's dstev; k is small). */
      std::pair<double, double>
      top_eigenpair(const std::vector<double> &alpha,
                    const std::vector<double> &beta)
      {
        const dealii::types::blas_int k = alpha.size();
        std::vector<double>           d(alpha), e(beta);
        e.resize(std::max<dealii::types::blas_int>(k - 1, 1));
        std::vector<double> z(std::size_t(k) * k);
        std::vector<double> work(
          std::max<dealii::types::blas_int>(1, 2 * k - 2));
        dealii::types::blas_int info = 0;
        dealii::stev(
          "V", &k, d.data(), e.data(), z.data(), &k, work.data(), &info);
        if (info != 0)
          throw std::runtime_error(
            "the stable step's Lanczos process: LAPACK dstev failed");
        // Ascending eigenvalues; eigenvectors in the columns of z.
        return {d[k - 1], z[std::size_t(k - 1) * k + (k - 1)]};
      }
    } // namespace



    EigenvalueEstimate
    largest_eigenvalue(const std::function<void(const std::vector<double> &,
                                                std::vector<double> &)> &apply,
                       const std::vector<double>                        &start,
                       const MPI_Comm                                    comm,
                       const double       relative_tolerance,
                       const unsigned int max_iterations)
    {
      const std::size_t n = start.size();
      auto              sums =
        [&](std::initializer_list<std::pair<const double *, const double *>>
              pairs) {
          std::vector<double> local;
          for (const auto &[a, b] : pairs)
            {
              double s = 0;
              for (std::size_t i = 0; i < n; ++i)
                s += a[i] * b[i];
              local.push_back(s);
            }
          std::vector<double> global(local.size());
          dealii::Utilities::MPI::sum(local, comm, global);
          return global;
        };

      std::vector<double> q(start), q_previous(n, 0.), w(n);
      EigenvalueEstimate  estimate;
      const double        norm = std::sqrt(sums({{q.data(), q.data()}})[0]);
      // A zero start (no free entry anywhere): nothing to act on, and 0 is
      // the largest eigenvalue on that space.
      if (norm == 0)
        {
          estimate.converged = true;
          return estimate;
        }
      for (double &x : q)
        x /= norm;

      std::vector<double> alpha, beta;
      double              beta_previous = 0;
      for (unsigned int k = 0; k < max_iterations; ++k)
        {
          apply(q, w);
          const double a = sums({{w.data(), q.data()}})[0];
          for (std::size_t i = 0; i < n; ++i)
            w[i] -= a * q[i] + beta_previous * q_previous[i];
          // Once more against q (local reorthogonalisation: the recurrence
          // alone leaves a round-off part along q), with |w|^2 in the same
          // reduction.
          const std::vector<double> c =
            sums({{w.data(), q.data()}, {w.data(), w.data()}});
          for (std::size_t i = 0; i < n; ++i)
            w[i] -= c[0] * q[i];
          alpha.push_back(a + c[0]);
          const double b = std::sqrt(std::max(c[1] - c[0] * c[0], 0.));

          const auto [theta, s_last] = top_eigenpair(alpha, beta);
          estimate.ritz_value        = theta;
          estimate.residual          = b * std::abs(s_last);
          estimate.iterations        = k + 1;
          // b = 0: the Krylov space is invariant, theta is exact.
          estimate.converged =
            estimate.residual <= relative_tolerance * std::abs(theta);
          if (estimate.converged)
            break;
          beta.push_back(b);
          for (std::size_t i = 0; i < n; ++i)
            {
              q_previous[i] = q[i];
              q[i]          = w[i] / b;
            }
          beta_previous = b;
        }
      return estimate;
    }
  } // namespace FEM
} // namespace perideal
