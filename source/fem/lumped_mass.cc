#include <perideal/fem/lumped_mass.h>

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

namespace perideal
{
  namespace FEM
  {
    void
    compute_lumped_mass(const dealii::Mapping<3>                &mapping,
                        const dealii::DoFHandler<3>             &dof_handler,
                        const dealii::AffineConstraints<double> &constraints,
                        const double                             density,
                        VectorType                              &mass)
    {
      const dealii::FiniteElement<3> &fe = dof_handler.get_fe();
      const dealii::Quadrature<3>     quadrature =
        fe.degree == 1 ?
              dealii::Quadrature<3>(dealii::QGauss<3>(2)) :
              dealii::Quadrature<3>(dealii::QGaussLobatto<3>(fe.degree + 1));
      dealii::FEValues<3> fe_values(mapping,
                                    fe,
                                    quadrature,
                                    dealii::update_values |
                                      dealii::update_JxW_values);
      const unsigned int  n_dofs = fe.n_dofs_per_cell();
      std::vector<dealii::types::global_dof_index> dofs(n_dofs);
      dealii::Vector<double>                       cell_mass(n_dofs);

      mass = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            cell_mass = 0;
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              for (unsigned int i = 0; i < n_dofs; ++i)
                cell_mass[i] +=
                  density * fe_values.shape_value(i, q) * fe_values.JxW(q);
            cell->get_dof_indices(dofs);
            // For a hanging node the row of the condensed mass C^T M C sums
            // to the master's share (C's rows sum to one), which is what
            // distributing the lumped entries gives.
            constraints.distribute_local_to_global(cell_mass, dofs, mass);
          }
      mass.compress(dealii::VectorOperation::add);
    }
  } // namespace FEM
} // namespace perideal
