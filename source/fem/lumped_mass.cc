#include <perideal/base/collective_error.h>
#include <perideal/base/input_error.h>
#include <perideal/base/thread_limit.h>
#include <perideal/fem/lumped_mass.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>
#include <string>

namespace perideal
{
  namespace FEM
  {
    void
    add_lumped_masses(const dealii::AffineConstraints<double> &constraints,
                      const dealii::Vector<double>            &cell_mass,
                      const std::vector<dealii::types::global_dof_index> &dofs,
                      VectorType                                         &mass)
    {
      for (unsigned int i = 0; i < dofs.size(); ++i)
        {
          const auto *entries = constraints.get_constraint_entries(dofs[i]);
          if (entries == nullptr)
            {
              mass(dofs[i]) += cell_mass[i];
              continue;
            }
          double sum = 0;
          for (const auto &entry : *entries)
            sum += std::abs(entry.second);
          for (const auto &entry : *entries)
            mass(entry.first) += cell_mass[i] * (std::abs(entry.second) / sum);
        }
    }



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
      // The GLL rule samples a coupling's weight only at the nodes, and
      // gives a node where the finite elements' weight vanishes (at the
      // inner edge of an overlap) no mass, though the cell's forces reach
      // it: from Q2 on the cell's nodal masses are scaled by the cell's
      // mean weight instead, by a Gauss rule (a positive mass wherever the
      // cell has weight, the cell's weighted mass in total).
      const bool mean_weight = weight && fe.degree >= 2;
      std::unique_ptr<dealii::FEValues<3>> gauss;
      if (mean_weight)
        gauss = std::make_unique<dealii::FEValues<3>>(
          mapping,
          fe,
          dealii::QGauss<3>(fe.degree + 1),
          dealii::update_quadrature_points | dealii::update_JxW_values);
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
            cell_mass          = 0;
            double cell_weight = 1;
            if (mean_weight)
              {
                gauss->reinit(cell);
                double integral = 0, volume = 0;
                for (unsigned int q = 0; q < gauss->n_quadrature_points; ++q)
                  {
                    integral +=
                      weight(gauss->quadrature_point(q)) * gauss->JxW(q);
                    volume += gauss->JxW(q);
                  }
                cell_weight = integral / volume;
              }
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              {
                const double rho =
                  mean_weight ? density * cell_weight :
                  weight ? density * weight(fe_values.quadrature_point(q)) :
                           density;
                for (unsigned int i = 0; i < n_dofs; ++i)
                  cell_mass[i] +=
                    rho * fe_values.shape_value(i, q) * fe_values.JxW(q);
              }
            cell->get_dof_indices(dofs);
            add_lumped_masses(constraints, cell_mass, dofs, mass);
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
      for (const std::string &e : Base::gather_errors(comm, error))
        if (!e.empty())
          throw InputError("Geometry/Mesh file", e);
    }
  } // namespace FEM
} // namespace perideal
