#include <perideal/base/thread_limit.h>
#include <perideal/fem/internal_force.h>
#include <perideal/materials/stress_measures.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parallel.h>
#include <deal.II/base/partitioner.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/vector.h>

#include <algorithm>
#include <cmath>
#include <cstring>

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
      std::vector<double> cell_table(static_cast<std::size_t>(n_q) * n_base *
                                     3);
      std::unordered_multimap<std::size_t, unsigned int> set_lookup;
      // FEValues on one thread: the same bits on any number
      // (Base::ScopedSingleThread).
      const Base::ScopedSingleThread one_thread;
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
                      cell_table[(q * n_base + a) * 3 + d] = g[d];
                  }
                const double w =
                  weight ? weight(fe_values.quadrature_point(q)) : 1.;
                weighted_jxw.push_back(fe_values.JxW(q) * w);
                point_weight.push_back(w);
              }
            gradient_set.push_back(
              find_or_add_gradient_set(cell_table, set_lookup));
            length.push_back(cell->minimum_vertex_distance() / fe.degree);
            centre.push_back(cell->center());
            ++n_cells;
          }
      cell_force.resize(static_cast<std::size_t>(n_cells) * n_dofs);

      // The fixed-size kernel needs dof i to move component i % 3 with
      // base function i / 3 (FESystem's order for FE_Q(p)^3).
      standard_layout = true;
      for (unsigned int i = 0; i < n_dofs; ++i)
        standard_layout =
          standard_layout && component[i] == i % 3 && base[i] == i / 3;

      // The linear law without damping on Q1 and Q2: the force of cells
      // that share a stiffness matrix is f = -K u (ElementStiffness).
      stiffness_kernel =
        standard_layout && !damping.active() &&
        law.get_law() == FEParameters::Law::linear_elastic &&
        ((n_base == 8 && n_q == 8) || (n_base == 27 && n_q == 27));
      if (stiffness_kernel)
        stiffness.reinit(n_cells,
                         n_base,
                         n_q,
                         gradient_set,
                         gradient,
                         weighted_jxw,
                         law.get_lambda(),
                         law.get_mu());
    }



    unsigned int
    InternalForce::find_or_add_gradient_set(
      const std::vector<double>                          &table,
      std::unordered_multimap<std::size_t, unsigned int> &lookup)
    {
      // Cells that are translates of each other (every cell of a box mesh
      // on one refinement level) have the same gradients to the bit: they
      // share one table, which keeps the kernel's data in cache.
      const std::size_t size = table.size();
      std::size_t       hash = size;
      for (const double x : table)
        {
          std::uint64_t bits;
          std::memcpy(&bits, &x, sizeof(bits));
          hash = (hash ^ bits) * 1099511628211ull;
        }
      // Equal bits, not equal values: a table shared is the cell's own.
      const auto range = lookup.equal_range(hash);
      for (auto it = range.first; it != range.second; ++it)
        if (std::memcmp(table.data(),
                        &gradient[static_cast<std::size_t>(it->second) * size],
                        size * sizeof(double)) == 0)
          return it->second;
      const unsigned int set = gradient.size() / size;
      gradient.insert(gradient.end(), table.begin(), table.end());
      lookup.emplace(hash, set);
      return set;
    }



    const double *
    InternalForce::cell_gradients(const unsigned int c) const
    {
      return &gradient[static_cast<std::size_t>(gradient_set[c]) * n_q *
                       n_base * 3];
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
        cell_values.resize(n_cells);
      if (stiffness_kernel && n_base == 8)
        return compute_by_stiffness<8, 8>(u, f, local_energy);
      if (stiffness_kernel && n_base == 27)
        return compute_by_stiffness<27, 27>(u, f, local_energy);
      if (!damped && standard_layout && n_base == 8 && n_q == 8)
        compute_undamped_cell_forces<8, 8>(u, with_energy);
      else if (!damped && standard_layout && n_base == 27 && n_q == 27)
        compute_undamped_cell_forces<27, 27>(u, with_energy);
      else
        compute_cell_forces(u, v, with_energy);
      if (with_energy)
        {
          *local_energy = 0;
          for (unsigned int c = 0; c < n_cells; ++c)
            *local_energy += cell_values[c];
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



    template <unsigned int n_base_fixed, unsigned int n_q_fixed>
    double
    InternalForce::undamped_cell_force(const unsigned int c,
                                       const double      *cu,
                                       double            *cf,
                                       const bool         with_energy) const
    {
      // compute_cell_forces() for one cell without damping, with the loop
      // bounds known to the compiler and the linear law inline: the same
      // operations in the same order, hence the same bits.
      constexpr unsigned int nb = n_base_fixed, nq = n_q_fixed, nd = 3 * nb;
      const bool   linear = law.get_law() == FEParameters::Law::linear_elastic;
      const double lambda = law.get_lambda(), mu = law.get_mu();
      for (unsigned int i = 0; i < nd; ++i)
        cf[i] = 0;
      const double *gc     = cell_gradients(c);
      double        energy = 0;
      for (unsigned int q = 0; q < nq; ++q)
        {
          const double *g = gc + q * nb * 3;
          // H in nine scalars, which stay in registers.
          double h00 = 0, h01 = 0, h02 = 0, h10 = 0, h11 = 0, h12 = 0, h20 = 0,
                 h21 = 0, h22 = 0;
          for (unsigned int a = 0; a < nb; ++a)
            {
              const double g0 = g[3 * a], g1 = g[3 * a + 1], g2 = g[3 * a + 2];
              const double u0 = cu[3 * a], u1 = cu[3 * a + 1],
                           u2 = cu[3 * a + 2];
              h00 += u0 * g0;
              h01 += u0 * g1;
              h02 += u0 * g2;
              h10 += u1 * g0;
              h11 += u1 * g1;
              h12 += u1 * g2;
              h20 += u2 * g0;
              h21 += u2 * g1;
              h22 += u2 * g2;
            }
          Tensor<2, 3> H;
          H[0][0] = h00;
          H[0][1] = h01;
          H[0][2] = h02;
          H[1][0] = h10;
          H[1][1] = h11;
          H[1][2] = h12;
          H[2][0] = h20;
          H[2][1] = h21;
          H[2][2] = h22;
          Tensor<2, 3> P;
          double       W = 0;
          if (linear)
            {
              const SymmetricTensor<2, 3> E = dealii::symmetrize(H);
              P = Tensor<2, 3>(law.elastic_stress(E));
              if (with_energy)
                {
                  const double tr = dealii::trace(E);
                  W               = 0.5 * lambda * tr * tr + mu * (E * E);
                }
            }
          else
            {
              P = law.first_piola(H);
              if (with_energy)
                W = law.energy_density(H);
            }
          const double JxW = weighted_jxw[c * nq + q];
          if (with_energy)
            energy += W * JxW;
          const double p00 = P[0][0], p01 = P[0][1], p02 = P[0][2],
                       p10 = P[1][0], p11 = P[1][1], p12 = P[1][2],
                       p20 = P[2][0], p21 = P[2][1], p22 = P[2][2];
          for (unsigned int a = 0; a < nb; ++a)
            {
              const double g0 = g[3 * a], g1 = g[3 * a + 1], g2 = g[3 * a + 2];
              cf[3 * a] -= (p00 * g0 + p01 * g1 + p02 * g2) * JxW;
              cf[3 * a + 1] -= (p10 * g0 + p11 * g1 + p12 * g2) * JxW;
              cf[3 * a + 2] -= (p20 * g0 + p21 * g1 + p22 * g2) * JxW;
            }
        }
      return energy;
    }



    template <unsigned int n_base_fixed, unsigned int n_q_fixed>
    void
    InternalForce::compute_undamped_cell_forces(const VectorType &u,
                                                const bool with_energy) const
    {
      constexpr unsigned int nd = 3 * n_base_fixed;
      auto cells = [&](const unsigned int begin, const unsigned int end) {
        double cu[nd];
        for (unsigned int c = begin; c < end; ++c)
          {
            const unsigned int *dof = &local_dof[c * nd];
            for (unsigned int i = 0; i < nd; ++i)
              cu[i] = u.local_element(dof[i]);
            const double energy = undamped_cell_force<n_base_fixed, n_q_fixed>(
              c,
              cu,
              &cell_force[static_cast<std::size_t>(c) * nd],
              with_energy);
            if (with_energy)
              cell_values[c] = energy;
          }
      };
      dealii::parallel::apply_to_subranges(0u, n_cells, cells, 64);
    }



    template <unsigned int n_base_fixed, unsigned int n_q_fixed>
    void
    InternalForce::compute_by_stiffness(const VectorType &u,
                                        VectorType       &f,
                                        double           *local_energy) const
    {
      // Two fixed halves of the cells, the first into f and the second
      // into f_second, added in that order: the same sums on one thread
      // (one half after the other) and on two (side by side).
      constexpr unsigned int nd          = 3 * n_base_fixed;
      constexpr unsigned int n_padded    = (nd + 7) / 8 * 8;
      const bool             with_energy = local_energy != nullptr;
      // cf holds a whole padded column (8 rows: the widest register).
      Assert(stiffness.n_padded_rows() <= n_padded, dealii::ExcInternalError());
      // The layout of f (the same ghosts), allocated on the first call.
      if (f_second.get_partitioner() != f.get_partitioner() &&
          (f_second.size() != f.size() ||
           !f_second.get_partitioner()->is_compatible(*f.get_partitioner())))
        f_second.reinit(f);
      auto half = [&](const unsigned int begin,
                      const unsigned int end,
                      VectorType        &dst,
                      double            &energy) {
        double                          cu[nd];
        alignas(64) double              cf[n_padded];
        dealii::types::global_dof_index dofs[nd];
        energy = 0;
        for (unsigned int c = begin; c < end; ++c)
          {
            const std::size_t first = static_cast<std::size_t>(c) * nd;
            for (unsigned int i = 0; i < nd; ++i)
              cu[i] = u.local_element(local_dof[first + i]);
            const unsigned int m = stiffness.matrix(c);
            if (m == ElementStiffness::no_matrix)
              energy += undamped_cell_force<n_base_fixed, n_q_fixed>(
                c, cu, cf, with_energy);
            else
              {
                stiffness.minus_product(m, cu, cf);
                if (with_energy)
                  {
                    // W = u.K u / 2 = -u.f / 2.
                    double e = 0;
                    for (unsigned int i = 0; i < nd; ++i)
                      e += cu[i] * cf[i];
                    energy -= 0.5 * e;
                  }
              }
            // Into dst: directly, or condensed by the hanging-node
            // constraints.
            if (!constrained[c])
              for (unsigned int i = 0; i < nd; ++i)
                dst.local_element(local_dof[first + i]) += cf[i];
            else
              {
                for (unsigned int i = 0; i < nd; ++i)
                  dofs[i] = global_dof[first + i];
                constraints.distribute_local_to_global(cf, cf + nd, dofs, dst);
              }
          }
      };
      double energy[2];
      run_in_two_halves(
        f,
        f_second,
        [&](VectorType &out) { half(0, n_cells / 2, out, energy[0]); },
        [&](VectorType &out) { half(n_cells / 2, n_cells, out, energy[1]); });
      if (with_energy)
        *local_energy = energy[0] + energy[1];
    }



    void
    InternalForce::compute_cell_forces(const VectorType &u,
                                       const VectorType &v,
                                       const bool        with_energy) const
    {
      const bool damped = damping.active();
      auto       cells = [&](const unsigned int begin, const unsigned int end) {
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
                const double *g = cell_gradients(c) + q * n_base * 3;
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
              cell_values[c] = energy;
          }
      };
      dealii::parallel::apply_to_subranges(0u, n_cells, cells, 64);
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
                const double *g = cell_gradients(c) + q * n_base * 3;
                Tensor<2, 3>  H;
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
      // The largest value of each cell in parallel, then the largest cell.
      cell_values.resize(n_cells);
      auto cells = [&](const unsigned int begin, const unsigned int end) {
        std::vector<double> cu(n_dofs);
        for (unsigned int c = begin; c < end; ++c)
          {
            for (unsigned int i = 0; i < n_dofs; ++i)
              cu[i] = u.local_element(local_dof[c * n_dofs + i]);
            double largest = 0;
            for (unsigned int q = 0; q < n_q; ++q)
              {
                if (point_weight[c * n_q + q] < 0.5)
                  continue;
                const double *g = cell_gradients(c) + q * n_base * 3;
                Tensor<2, 3>  H;
                for (unsigned int i = 0; i < n_dofs; ++i)
                  for (unsigned int d = 0; d < 3; ++d)
                    H[component[i]][d] += cu[i] * g[3 * base[i] + d];
                largest =
                  std::max(largest,
                           Materials::von_mises_stress(law.cauchy_stress(H)));
              }
            cell_values[c] = largest;
          }
      };
      dealii::parallel::apply_to_subranges(0u, n_cells, cells, 64);
      std::pair<double, dealii::Point<3>> largest(0., dealii::Point<3>());
      for (unsigned int c = 0; c < n_cells; ++c)
        if (cell_values[c] > largest.first)
          largest = {cell_values[c], centre[c]};
      return largest;
    }
  } // namespace FEM
} // namespace perideal
