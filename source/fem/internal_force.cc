#include <perideal/fem/internal_force.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parallel.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/vector.h>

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
      const dealii::FiniteElement<3> &fe = dof_handler.get_fe();
      // Gauss rule of degree+1 points: exact for the linear stiffness of
      // an affine cell, and the usual full integration otherwise.
      const dealii::QGauss<3> quadrature(fe.degree + 1);
      dealii::FEValues<3>     fe_values(mapping,
                                    fe,
                                    quadrature,
                                    dealii::update_gradients |
                                      dealii::update_JxW_values |
                                      dealii::update_quadrature_points);
      n_dofs = fe.n_dofs_per_cell();
      n_base = fe.base_element(0).n_dofs_per_cell();
      n_q    = quadrature.size();
      component.resize(n_dofs);
      base.resize(n_dofs);
      for (unsigned int i = 0; i < n_dofs; ++i)
        {
          component[i] = fe.system_to_component_index(i).first;
          base[i]      = fe.system_to_component_index(i).second;
        }

      // A vector with the layout of the state, for the local indices.
      const dealii::IndexSet owned = dof_handler.locally_owned_dofs();
      dealii::IndexSet       relevant;
      dealii::DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
      const dealii::Utilities::MPI::Partitioner partitioner(
        owned, relevant, dof_handler.get_communicator());

      std::vector<dealii::types::global_dof_index> dofs(n_dofs);
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            cell->get_dof_indices(dofs);
            bool any_constrained = false;
            for (unsigned int i = 0; i < n_dofs; ++i)
              {
                global_dof.push_back(dofs[i]);
                local_dof.push_back(partitioner.global_to_local(dofs[i]));
                any_constrained =
                  any_constrained || constraints.is_constrained(dofs[i]);
              }
            constrained.push_back(any_constrained);
            // The gradient of scalar base function a: that of the cell dof
            // of component 0 with base index a.
            for (unsigned int q = 0; q < n_q; ++q)
              {
                for (unsigned int a = 0; a < n_base; ++a)
                  {
                    const Tensor<1, 3> g =
                      fe_values.shape_grad(fe.component_to_system_index(0, a),
                                           q);
                    for (unsigned int d = 0; d < 3; ++d)
                      gradient.push_back(g[d]);
                  }
                const double w =
                  weight ? weight(fe_values.quadrature_point(q)) : 1.;
                weighted_jxw.push_back(fe_values.JxW(q) * w);
                point_weight.push_back(w);
              }
            length.push_back(cell->minimum_vertex_distance() / fe.degree);
            centre.push_back(cell->center());
            ++n_cells;
          }
      cell_force.resize(static_cast<std::size_t>(n_cells) * n_dofs);
    }



    void
    InternalForce::compute(const VectorType &u,
                           const VectorType &v,
                           VectorType       &f,
                           double           *local_energy) const
    {
      const bool damped      = damping.active();
      const bool with_energy = local_energy != nullptr;
      if (with_energy)
        cell_energy.resize(n_cells);
      auto cells = [&](const unsigned int begin, const unsigned int end) {
        std::vector<double> cu(n_dofs), cv(n_dofs);
        for (unsigned int c = begin; c < end; ++c)
          {
            const unsigned int *dof = &local_dof[c * n_dofs];
            for (unsigned int i = 0; i < n_dofs; ++i)
              cu[i] = u.local_element(dof[i]);
            if (damped)
              for (unsigned int i = 0; i < n_dofs; ++i)
                cv[i] = v.local_element(dof[i]);
            double *cf = &cell_force[static_cast<std::size_t>(c) * n_dofs];
            for (unsigned int i = 0; i < n_dofs; ++i)
              cf[i] = 0;
            double energy = 0;
            for (unsigned int q = 0; q < n_q; ++q)
              {
                const double *g =
                  &gradient[(static_cast<std::size_t>(c) * n_q + q) * n_base *
                            3];
                // H = grad u, G = grad v at the point (the element is
                // primitive: dof i moves component[i] with base[i]).
                Tensor<2, 3> H, G;
                for (unsigned int i = 0; i < n_dofs; ++i)
                  {
                    const double *ga = g + 3 * base[i];
                    for (unsigned int d = 0; d < 3; ++d)
                      H[component[i]][d] += cu[i] * ga[d];
                    if (damped)
                      for (unsigned int d = 0; d < 3; ++d)
                        G[component[i]][d] += cv[i] * ga[d];
                  }
                Tensor<2, 3> P = law.first_piola(H);
                if (with_energy)
                  energy += law.energy_density(H) * weighted_jxw[c * n_q + q];
                if (damped)
                  {
                    const SymmetricTensor<2, 3> D = dealii::symmetrize(G);
                    P +=
                      Tensor<2, 3>(damping.stiffness * law.elastic_stress(D));
                    const double trD = dealii::trace(D);
                    if (trD < 0)
                      {
                        const double h = length[c];
                        const double q_visc =
                          damping.density * h *
                          (damping.linear * damping.wave_speed * (-trD) +
                           damping.quadratic * h * trD * trD);
                        for (unsigned int d = 0; d < 3; ++d)
                          P[d][d] += q_visc;
                      }
                  }
                const double JxW = weighted_jxw[c * n_q + q];
                for (unsigned int i = 0; i < n_dofs; ++i)
                  {
                    const double *ga = g + 3 * base[i];
                    const auto   &Pc = P[component[i]];
                    cf[i] -=
                      (Pc[0] * ga[0] + Pc[1] * ga[1] + Pc[2] * ga[2]) * JxW;
                  }
              }
            if (with_energy)
              cell_energy[c] = energy;
          }
      };
      dealii::parallel::apply_to_subranges(0u, n_cells, cells, 64);
      if (with_energy)
        {
          *local_energy = 0;
          for (unsigned int c = 0; c < n_cells; ++c)
            *local_energy += cell_energy[c];
        }

      // Scatter: cells without hanging nodes add directly, the others are
      // condensed by the constraints.
      f = 0;
      dealii::Vector<double>                       cf(n_dofs);
      std::vector<dealii::types::global_dof_index> dofs(n_dofs);
      for (unsigned int c = 0; c < n_cells; ++c)
        {
          const double *in = &cell_force[static_cast<std::size_t>(c) * n_dofs];
          if (!constrained[c])
            for (unsigned int i = 0; i < n_dofs; ++i)
              f.local_element(local_dof[c * n_dofs + i]) += in[i];
          else
            {
              for (unsigned int i = 0; i < n_dofs; ++i)
                {
                  cf[i]   = in[i];
                  dofs[i] = global_dof[c * n_dofs + i];
                }
              constraints.distribute_local_to_global(cf, dofs, f);
            }
        }
      f.compress(dealii::VectorOperation::add);
    }



    double
    InternalForce::strain_energy(const VectorType &u) const
    {
      // The gradients of compute(), the energy density at each point.
      auto cells = [&](const unsigned int begin, const unsigned int end) {
        std::vector<double> cu(n_dofs);
        double              energy = 0;
        for (unsigned int c = begin; c < end; ++c)
          {
            for (unsigned int i = 0; i < n_dofs; ++i)
              cu[i] = u.local_element(local_dof[c * n_dofs + i]);
            for (unsigned int q = 0; q < n_q; ++q)
              {
                const double *g =
                  &gradient[(static_cast<std::size_t>(c) * n_q + q) * n_base *
                            3];
                Tensor<2, 3> H;
                for (unsigned int i = 0; i < n_dofs; ++i)
                  for (unsigned int d = 0; d < 3; ++d)
                    H[component[i]][d] += cu[i] * g[3 * base[i] + d];
                energy += law.energy_density(H) * weighted_jxw[c * n_q + q];
              }
          }
        return energy;
      };
      const double energy = dealii::parallel::accumulate_from_subranges<double>(
        cells, 0u, n_cells, 64);
      return dealii::Utilities::MPI::sum(energy,
                                         dof_handler.get_communicator());
    }



    std::pair<double, dealii::Point<3>>
    InternalForce::max_von_mises(const VectorType &u) const
    {
      std::pair<double, dealii::Point<3>> largest(0., dealii::Point<3>());
      std::vector<double>                 cu(n_dofs);
      for (unsigned int c = 0; c < n_cells; ++c)
        {
          for (unsigned int i = 0; i < n_dofs; ++i)
            cu[i] = u.local_element(local_dof[c * n_dofs + i]);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              if (point_weight[c * n_q + q] < 0.5)
                continue;
              const double *g =
                &gradient[(static_cast<std::size_t>(c) * n_q + q) * n_base * 3];
              Tensor<2, 3> H;
              for (unsigned int i = 0; i < n_dofs; ++i)
                for (unsigned int d = 0; d < 3; ++d)
                  H[component[i]][d] += cu[i] * g[3 * base[i] + d];
              const SymmetricTensor<2, 3> s =
                dealii::deviator(law.cauchy_stress(H));
              const double von_mises = std::sqrt(1.5 * (s * s));
              if (von_mises > largest.first)
                largest = {von_mises, centre[c]};
            }
        }
      return largest;
    }
  } // namespace FEM
} // namespace perideal
