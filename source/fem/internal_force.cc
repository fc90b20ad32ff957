#include <perideal/fem/internal_force.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_values.h>

#include <cmath>

namespace perideal
{
  namespace FEM
  {
    using dealii::SymmetricTensor;
    using dealii::Tensor;

    ElasticLaw::ElasticLaw(const FEParameters::Law law,
                           const double            lambda,
                           const double            mu)
      : law(law)
      , lambda(lambda)
      , mu(mu)
    {}



    Tensor<2, 3>
    ElasticLaw::first_piola(const Tensor<2, 3> &H) const
    {
      if (law == FEParameters::Law::linear_elastic)
        return Tensor<2, 3>(elastic_stress(dealii::symmetrize(H)));
      // E = (H + H^T + H^T H) / 2, S = C : E, P = F S.
      const SymmetricTensor<2, 3> E =
        dealii::symmetrize(H + 0.5 * dealii::transpose(H) * H);
      Tensor<2, 3> F = H;
      for (unsigned int d = 0; d < 3; ++d)
        F[d][d] += 1;
      return F * Tensor<2, 3>(elastic_stress(E));
    }



    double
    ElasticLaw::energy_density(const Tensor<2, 3> &H) const
    {
      const SymmetricTensor<2, 3> E =
        law == FEParameters::Law::linear_elastic ?
          dealii::symmetrize(H) :
          dealii::symmetrize(H + 0.5 * dealii::transpose(H) * H);
      const double tr = dealii::trace(E);
      return 0.5 * lambda * tr * tr + mu * (E * E);
    }



    SymmetricTensor<2, 3>
    ElasticLaw::cauchy_stress(const Tensor<2, 3> &H) const
    {
      if (law == FEParameters::Law::linear_elastic)
        return elastic_stress(dealii::symmetrize(H));
      Tensor<2, 3> F = H;
      for (unsigned int d = 0; d < 3; ++d)
        F[d][d] += 1;
      const SymmetricTensor<2, 3> E =
        dealii::symmetrize(H + 0.5 * dealii::transpose(H) * H);
      const Tensor<2, 3> sigma = F * Tensor<2, 3>(elastic_stress(E)) *
                                 dealii::transpose(F) / dealii::determinant(F);
      return dealii::symmetrize(sigma);
    }



    InternalForce::InternalForce(
      const dealii::Mapping<3>                &mapping,
      const dealii::DoFHandler<3>             &dof_handler,
      const dealii::AffineConstraints<double> &constraints,
      const ElasticLaw                        &law,
      const Damping                           &damping,
      const WeightFunction                    &weight)
      : mapping(mapping)
      , dof_handler(dof_handler)
      , constraints(constraints)
      , law(law)
      , damping(damping)
    {
      if (!weight)
        return;
      const dealii::QGauss<3> quadrature(dof_handler.get_fe().degree + 1);
      dealii::FEValues<3>     fe_values(mapping,
                                    dof_handler.get_fe(),
                                    quadrature,
                                    dealii::update_quadrature_points);
      const unsigned int      n_q = quadrature.size();
      quadrature_weight.assign(
        dof_handler.get_triangulation().n_active_cells() * n_q, 1.);
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            for (unsigned int q = 0; q < n_q; ++q)
              quadrature_weight[cell->active_cell_index() * n_q + q] =
                weight(fe_values.quadrature_point(q));
          }
    }



    void
    InternalForce::compute(const VectorType &u,
                           const VectorType &v,
                           VectorType       &f) const
    {
      const dealii::FiniteElement<3> &fe = dof_handler.get_fe();
      // Gauss rule of degree+1 points: exact for the linear stiffness of
      // an affine cell, and the usual full integration otherwise.
      const dealii::QGauss<3> quadrature(fe.degree + 1);
      dealii::FEValues<3>     fe_values(mapping,
                                    fe,
                                    quadrature,
                                    dealii::update_gradients |
                                      dealii::update_JxW_values);
      const unsigned int      n_dofs = fe.n_dofs_per_cell();
      const unsigned int      n_q    = quadrature.size();
      std::vector<dealii::types::global_dof_index> dofs(n_dofs);
      dealii::Vector<double>    cell_u(n_dofs), cell_v(n_dofs), cell_f(n_dofs);
      std::vector<Tensor<2, 3>> H(n_q), G(n_q);
      std::vector<unsigned int> component(n_dofs);
      for (unsigned int i = 0; i < n_dofs; ++i)
        component[i] = fe.system_to_component_index(i).first;
      const bool damped = damping.active();

      f = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < n_dofs; ++i)
              cell_u[i] = u(dofs[i]);
            if (damped)
              for (unsigned int i = 0; i < n_dofs; ++i)
                cell_v[i] = v(dofs[i]);
            // The element is primitive: shape_grad(i, q) is the gradient of
            // the one non-zero component of phi_i.
            for (unsigned int q = 0; q < n_q; ++q)
              {
                H[q] = 0;
                G[q] = 0;
                for (unsigned int i = 0; i < n_dofs; ++i)
                  {
                    const Tensor<1, 3> &g = fe_values.shape_grad(i, q);
                    for (unsigned int d = 0; d < 3; ++d)
                      H[q][component[i]][d] += cell_u[i] * g[d];
                    if (damped)
                      for (unsigned int d = 0; d < 3; ++d)
                        G[q][component[i]][d] += cell_v[i] * g[d];
                  }
              }
            const double h = cell->minimum_vertex_distance() / fe.degree;
            cell_f         = 0;
            for (unsigned int q = 0; q < n_q; ++q)
              {
                Tensor<2, 3> P = law.first_piola(H[q]);
                if (damped)
                  {
                    const SymmetricTensor<2, 3> D = dealii::symmetrize(G[q]);
                    P +=
                      Tensor<2, 3>(damping.stiffness * law.elastic_stress(D));
                    const double trD = dealii::trace(D);
                    if (trD < 0)
                      {
                        const double q_visc =
                          damping.density * h *
                          (damping.linear * damping.wave_speed * (-trD) +
                           damping.quadratic * h * trD * trD);
                        for (unsigned int d = 0; d < 3; ++d)
                          P[d][d] += q_visc;
                      }
                  }
                const double JxW =
                  quadrature_weight.empty() ?
                    fe_values.JxW(q) :
                    fe_values.JxW(q) *
                      quadrature_weight[cell->active_cell_index() * n_q + q];
                for (unsigned int i = 0; i < n_dofs; ++i)
                  cell_f[i] -=
                    (P[component[i]] * fe_values.shape_grad(i, q)) * JxW;
              }
            constraints.distribute_local_to_global(cell_f, dofs, f);
          }
      f.compress(dealii::VectorOperation::add);
    }



    double
    InternalForce::strain_energy(const VectorType &u) const
    {
      const dealii::FiniteElement<3>          &fe = dof_handler.get_fe();
      const dealii::QGauss<3>                  quadrature(fe.degree + 1);
      dealii::FEValues<3>                      fe_values(mapping,
                                    fe,
                                    quadrature,
                                    dealii::update_gradients |
                                      dealii::update_JxW_values);
      std::vector<Tensor<2, 3>>                grad(quadrature.size());
      const dealii::FEValuesExtractors::Vector displacement(0);
      double                                   energy = 0;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            fe_values[displacement].get_function_gradients(u, grad);
            for (unsigned int q = 0; q < quadrature.size(); ++q)
              energy +=
                law.energy_density(grad[q]) * fe_values.JxW(q) *
                (quadrature_weight.empty() ?
                   1. :
                   quadrature_weight[cell->active_cell_index() *
                                       quadrature.size() +
                                     q]);
          }
      return dealii::Utilities::MPI::sum(energy,
                                         dof_handler.get_communicator());
    }
  } // namespace FEM
} // namespace perideal
