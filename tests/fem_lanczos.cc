// The Lanczos estimate of the largest eigenvalue behind the finite element
// stable step (FEM::largest_eigenvalue()), on operators with a known
// spectrum:
// - a diagonal operator distributed over the processes, eigenvalues
//   1 + 99 (g / (N - 1))^2 of the global index g (N = 2000): the top is
//   100, its neighbours lie 0.1% below it. The Ritz value must be below
//   100, Ritz value + residual at or above it and within 0.2% of it (the
//   residual is 0.1% of theta at convergence), the same on every process;
// - the 1D Dirichlet Laplacian tridiag(-1, 2, -1) of order 400 on each
//   process alone: lambda_max = 4 sin^2(N pi / (2 (N + 1))), with a
//   tightly clustered top; the same bounds.
// Reporting the Ritz value alone (the power iteration's side) fails the
// second check of each.
#include <perideal/fem/lanczos.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <cmath>

using namespace dealii;
using namespace perideal;

namespace
{
  void
  check_bounds(const FEM::EigenvalueEstimate &e,
               const double                   exact,
               const std::string             &name,
               const MPI_Comm                 comm)
  {
    const std::string detail =
      "theta " + perideal_tests::to_string(e.ritz_value) + " residual " +
      perideal_tests::to_string(e.residual) + " exact " +
      perideal_tests::to_string(exact);
    perideal_tests::check(e.converged, name + ": converged", detail);
    perideal_tests::check(e.ritz_value <= exact * (1 + 1e-12),
                          name + ": Ritz value below lambda_max",
                          detail);
    perideal_tests::check(e.upper() >= exact * (1 - 1e-12),
                          name + ": Ritz value + residual above lambda_max",
                          detail);
    perideal_tests::check(e.upper() <= exact * (1 + 2e-3),
                          name + ": within 0.2% of lambda_max",
                          detail);
    const double spread = Utilities::MPI::max(e.upper(), comm) -
                          Utilities::MPI::min(e.upper(), comm);
    perideal_tests::check(spread == 0, name + ": the same on every process");
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                   comm = MPI_COMM_WORLD;
  if (Utilities::MPI::this_mpi_process(comm) == 0)
    perideal_tests::initlog();

  {
    const unsigned int  N     = 2000;
    const unsigned int  p     = Utilities::MPI::this_mpi_process(comm);
    const unsigned int  P     = Utilities::MPI::n_mpi_processes(comm);
    const unsigned int  begin = N * p / P, end = N * (p + 1) / P;
    std::vector<double> d, start;
    for (unsigned int g = begin; g < end; ++g)
      {
        const double x = g / double(N - 1);
        d.push_back(1 + 99 * x * x);
        start.push_back(1 + 0.5 * std::sin(7.3 * g));
      }
    const auto apply = [&](const std::vector<double> &v,
                           std::vector<double>       &w) {
      for (unsigned int i = 0; i < d.size(); ++i)
        w[i] = d[i] * v[i];
    };
    check_bounds(FEM::largest_eigenvalue(apply, start, comm, 1e-3, 200),
                 100.,
                 "diagonal",
                 comm);
  }

  {
    const unsigned int  N = 400;
    std::vector<double> start(N);
    for (unsigned int i = 0; i < N; ++i)
      start[i] = 1 + 0.5 * std::sin(3.1 * i);
    const auto apply = [&](const std::vector<double> &v,
                           std::vector<double>       &w) {
      for (unsigned int i = 0; i < N; ++i)
        w[i] = 2 * v[i] - (i > 0 ? v[i - 1] : 0.) - (i + 1 < N ? v[i + 1] : 0.);
    };
    const double s = std::sin(N * M_PI / (2. * (N + 1)));
    check_bounds(
      FEM::largest_eigenvalue(apply, start, MPI_COMM_SELF, 1e-3, 200),
      4 * s * s,
      "1D Laplacian",
      comm);
  }
}
