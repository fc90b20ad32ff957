#include <perideal/base/input_error.h>
#include <perideal/base/thread_limit.h>
#include <perideal/fem/lumped_mass.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <sstream>
#include <string>

namespace perideal
{
  namespace FEM
  {
    void
    compute_lumped_mass(const dealii::Mapping<3>                &mapping,
                        const dealii::DoFHandler<3>             &dof_handler,
                        const dealii::AffineConstraints<double> &constraints,
                        const double                             density,
                        VectorType                              &mass,
                        const WeightFunction                    &weight)
    {
      const dealii::FiniteElement<3> &fe = dof_handler.get_fe();
      const dealii::Quadrature<3>     quadrature =
        fe.degree == 1 ?
              dealii::Quadrature<3>(dealii::QGauss<3>(2)) :
              dealii::Quadrature<3>(dealii::QGaussLobatto<3>(fe.degree + 1));
      dealii::FEValues<3> fe_values(
        mapping,
        fe,
        quadrature,
        dealii::update_values | dealii::update_JxW_values |
          (weight ? dealii::update_quadrature_points : dealii::update_default));
      const unsigned int n_dofs = fe.n_dofs_per_cell();
      std::vector<dealii::types::global_dof_index> dofs(n_dofs);
      dealii::Vector<double>                       cell_mass(n_dofs);

      // On one thread: deal.II's FEValues give the last bits of JxW
      // differently on two (Base::ScopedSingleThread).
      const Base::ScopedSingleThread one_thread;
      mass = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            cell_mass = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                const double rho =
                  weight ? density * weight(fe_values.quadrature_point(q)) :
                           density;
                for (unsigned int i = 0; i < n_dofs; ++i)
                  cell_mass[i] +=
                    rho * fe_values.shape_value(i, q) * fe_values.JxW(q);
              }
            cell->get_dof_indices(dofs);
            // For a hanging node the row of the condensed mass C^T M C sums
            // to the master's share (C's rows sum to one), which is what
            // distributing the lumped entries gives.
            constraints.distribute_local_to_global(cell_mass, dofs, mass);
          }
      mass.compress(dealii::VectorOperation::add);
    }



    void
    check_positive_masses(const VectorType                &mass,
                          const std::vector<std::uint8_t> &constrained,
                          const dealii::DoFHandler<3>     &dof_handler,
                          const MPI_Comm                   comm)
    {
      // The first offending dof of this process, then of all processes.
      std::string error;
      for (unsigned int l = 0; l < mass.locally_owned_size() && error.empty();
           ++l)
        if (!constrained[l] && !(mass.local_element(l) > 0))
          {
            const dealii::types::global_dof_index g =
              mass.get_partitioner()->local_to_global(l);
            std::vector<dealii::types::global_dof_index> dofs(
              dof_handler.get_fe().n_dofs_per_cell());
            std::ostringstream msg;
            msg << "the lumped mass of degree of freedom " << g << " is "
                << mass.local_element(l);
            for (const auto &cell : dof_handler.active_cell_iterators())
              if (cell->is_locally_owned())
                {
                  cell->get_dof_indices(dofs);
                  if (std::find(dofs.begin(), dofs.end(), g) != dofs.end())
                    {
                      msg << " (cell " << cell->id() << " with centre ("
                          << cell->center() << ") and volume "
                          << cell->measure() << " m^3)";
                      break;
                    }
                }
            msg << "; every unconstrained lumped mass must be positive: a "
                   "cell of zero or negative volume (inverted, degenerate) or "
                   "a density that is not positive";
            error = msg.str();
          }
      for (const std::string &e :
           dealii::Utilities::MPI::all_gather(comm, error))
        if (!e.empty())
          throw InputError("Geometry/Mesh file", e);
    }
  } // namespace FEM
} // namespace perideal
