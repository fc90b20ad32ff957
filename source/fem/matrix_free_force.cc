#include <perideal/fem/matrix_free_force.h>
#include <perideal/materials/stress_measures.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/parallel.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/thread_management.h>
#include <deal.II/base/vectorization.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace perideal
{
  namespace FEM
  {
    using dealii::Tensor;

    namespace
    {
      using VA         = dealii::VectorizedArray<double>;
      using MatrixFree = dealii::MatrixFree<3, double, VA>;
      using Range      = std::pair<unsigned int, unsigned int>;

      /** The Green strain E (SVK) or the small strain sym(H) (linear) as
       * the six entries 00, 11, 22, 01, 02, 12. */
      template <bool svk, typename Number>
      DEAL_II_ALWAYS_INLINE inline void
      strain(const Tensor<2, 3, Number> &H, Number (&E)[6])
      {
        for (unsigned int k = 0; k < 6; ++k)
          {
            const unsigned int i = Materials::symmetric_entries[k][0],
                               j = Materials::symmetric_entries[k][1];
            Number e             = H[i][j] + H[j][i];
            if (svk)
              e += H[0][i] * H[0][j] + H[1][i] * H[1][j] + H[2][i] * H[2][j];
            E[k] = 0.5 * e;
          }
      }

      /** First Piola-Kirchhoff stress of ElasticLaw::first_piola() for
       * any number type: S = lambda tr(E) I + 2 mu E, P = (I + H) S (SVK)
       * or P = S (linear). */
      template <bool svk, typename Number>
      DEAL_II_ALWAYS_INLINE inline Tensor<2, 3, Number>
      first_piola(const Tensor<2, 3, Number> &H,
                  const double                lambda,
                  const double                two_mu)
      {
        Number E[6];
        strain<svk>(H, E);
        const Number         ltr = lambda * (E[0] + E[1] + E[2]);
        Tensor<2, 3, Number> S;
        S[0][0] = two_mu * E[0] + ltr;
        S[1][1] = two_mu * E[1] + ltr;
        S[2][2] = two_mu * E[2] + ltr;
        S[0][1] = S[1][0] = two_mu * E[3];
        S[0][2] = S[2][0] = two_mu * E[4];
        S[1][2] = S[2][1] = two_mu * E[5];
        if (!svk)
          return S;
        Tensor<2, 3, Number> P = S;
        for (unsigned int i = 0; i < 3; ++i)
          for (unsigned int j = 0; j < 3; ++j)
            P[i][j] +=
              H[i][0] * S[0][j] + H[i][1] * S[1][j] + H[i][2] * S[2][j];
        return P;
      }

      /** W = lambda/2 tr(E)^2 + mu E : E. */
      template <bool svk, typename Number>
      DEAL_II_ALWAYS_INLINE inline Number
      energy_density(const Tensor<2, 3, Number> &H,
                     const double                lambda,
                     const double                mu)
      {
        Number E[6];
        strain<svk>(H, E);
        const Number tr = E[0] + E[1] + E[2];
        return 0.5 * lambda * tr * tr +
               mu * (E[0] * E[0] + E[1] * E[1] + E[2] * E[2] +
                     2. * (E[3] * E[3] + E[4] * E[4] + E[5] * E[5]));
      }
    } // namespace



    struct MatrixFreeInternalForce::Data
    {
      MatrixFree   matrix_free;
      unsigned int degree = 0, n_q = 0;
      bool         svk    = false;
      double       lambda = 0, mu = 0;
      Damping      damping;
      ElasticLaw   law;
      bool         weighted = false;
      /** w at point q of cell batch b: [b * n_q + q] (empty without a
       * weight). */
      dealii::AlignedVector<VA> weight;
      /** Smallest vertex distance / degree per cell batch (bulk
       * viscosity). */
      dealii::AlignedVector<VA> length;

      /** Vectors in MatrixFree's layout for states given in another one,
       * and the local index in that other layout of each of MatrixFree's
       * ghosts (for the partitioner it was made for). */
      mutable VectorType u_work, v_work, f_work;
      /** The second half's forces (see cell_halves()). */
      mutable VectorType                f_second;
      mutable std::vector<unsigned int> ghost_source;
      /** Strain energy of each cell batch from the last force pass that
       * asked for it: summed in batch order, the same on any number of
       * threads. */
      mutable std::vector<double> batch_energy;
      mutable std::shared_ptr<const dealii::Utilities::MPI::Partitioner>
        ghost_source_partitioner;

      explicit Data(const ElasticLaw &law)
        : law(law)
      {}

      /**
       * The loop of MatrixFree::cell_loop() with @p cells, in two halves of
       * the cell batches: the first into @p dst, the second into f_second,
       * added in this order, on two threads when there are two. Debian's
       * deal.II is built on oneTBB, which turns MatrixFree's own task
       * scheme off; the fixed split gives the same sums on one thread and
       * on two.
       */
      template <typename Cells>
      void
      cell_halves(const Cells      &cells,
                  VectorType       &dst,
                  const VectorType &u) const;

      /** @p in itself if it has MatrixFree's layout, else its copy in
       * @p work (with ghosts if @p in has them). */
      const VectorType &
      import(const VectorType &in, VectorType &work) const;

      /** The kernels of polynomial degree p. */
      template <int p>
      void
      setup(const WeightFunction &w);
      template <int p, bool svk, bool damped>
      void
      force(VectorType       &dst,
            const VectorType &u,
            const VectorType &v,
            const bool        with_energy) const;
      template <int p, bool svk>
      double
      energy(const VectorType &u) const;
      template <int p>
      std::pair<double, dealii::Point<3>>
      von_mises(const VectorType &u) const;
    };



    const VectorType &
    MatrixFreeInternalForce::Data::import(const VectorType &in,
                                          VectorType       &work) const
    {
      const auto &own = matrix_free.get_vector_partitioner();
      if (in.partitioners_are_compatible(*own))
        return in;
      const auto        &other   = in.get_partitioner();
      const unsigned int n_owned = own->locally_owned_size();
      AssertThrow(other->local_range() == own->local_range(),
                  dealii::ExcMessage(
                    "the vector's owned dofs are not those of the DoFHandler"));
      work.zero_out_ghost_values();
      std::copy(in.begin(), in.begin() + n_owned, work.begin());
      if (!in.has_ghost_elements())
        return work; // MatrixFree's loop imports the ghosts itself.
      if (ghost_source_partitioner != other)
        {
          const dealii::IndexSet &ghosts = own->ghost_indices();
          ghost_source.resize(ghosts.n_elements());
          unsigned int k = 0;
          for (const auto g : ghosts)
            {
              AssertThrow(other->is_ghost_entry(g),
                          dealii::ExcMessage(
                            "the vector lacks ghosts of the owned cells"));
              ghost_source[k++] = other->global_to_local(g);
            }
          ghost_source_partitioner = other;
        }
      for (unsigned int k = 0; k < ghost_source.size(); ++k)
        work.local_element(n_owned + k) = in.local_element(ghost_source[k]);
      work.set_ghost_state(true);
      return work;
    }



    template <int p>
    void
    MatrixFreeInternalForce::Data::setup(const WeightFunction &w)
    {
      dealii::FEEvaluation<3, p, p + 1, 3, double, VA> phi(matrix_free);
      const unsigned int n_batches = matrix_free.n_cell_batches();
      n_q                          = phi.n_q_points;
      weighted                     = static_cast<bool>(w);
      if (weighted)
        weight.resize(static_cast<std::size_t>(n_batches) * n_q);
      length.resize(n_batches);
      for (unsigned int b = 0; b < n_batches; ++b)
        {
          const unsigned int n_lanes =
            matrix_free.n_active_entries_per_cell_batch(b);
          for (unsigned int l = 0; l < VA::size(); ++l)
            length[b][l] =
              matrix_free.get_cell_iterator(b, std::min(l, n_lanes - 1))
                ->minimum_vertex_distance() /
              p;
          if (!weighted)
            continue;
          phi.reinit(b);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const dealii::Point<3, VA> x = phi.quadrature_point(q);
              VA                         value(0.);
              for (unsigned int l = 0; l < n_lanes; ++l)
                value[l] = w(dealii::Point<3>(x[0][l], x[1][l], x[2][l]));
              weight[static_cast<std::size_t>(b) * n_q + q] = value;
            }
        }
    }



    template <int p, bool svk, bool damped>
    void
    MatrixFreeInternalForce::Data::force(VectorType       &dst,
                                         const VectorType &u,
                                         const VectorType &v,
                                         const bool        with_energy) const
    {
      const double two_mu = 2. * mu;
      if (with_energy)
        batch_energy.assign(matrix_free.n_cell_batches(), 0.);
      const std::function<void(
        const MatrixFree &, VectorType &, const VectorType &, const Range &)>
        cells = [&](const MatrixFree &,
                    VectorType       &out,
                    const VectorType &in,
                    const Range      &range) {
          dealii::FEEvaluation<3, p, p + 1, 3, double, VA> phi(matrix_free);
          dealii::FEEvaluation<3, p, p + 1, 3, double, VA> phi_v(matrix_free);
          for (unsigned int b = range.first; b < range.second; ++b)
            {
              phi.reinit(b);
              phi.gather_evaluate(in, dealii::EvaluationFlags::gradients);
              if (damped)
                {
                  phi_v.reinit(b);
                  phi_v.gather_evaluate(v, dealii::EvaluationFlags::gradients);
                }
              const VA *w =
                weighted ? &weight[static_cast<std::size_t>(b) * n_q] : nullptr;
              VA energy(0.);
              for (unsigned int q = 0; q < n_q; ++q)
                {
                  const Tensor<2, 3, VA> H = phi.get_gradient(q);
                  Tensor<2, 3, VA> P = first_piola<svk>(H, lambda, two_mu);
                  if (with_energy)
                    energy += (weighted ? w[q] : VA(1.)) *
                              energy_density<svk>(H, lambda, mu) * phi.JxW(q);
                  if (damped)
                    {
                      // Stiffness-proportional stress beta C : D and, in
                      // compression, the bulk viscosity pressure of
                      // InternalForce (min(tr D, 0) switches it per lane).
                      const Tensor<2, 3, VA> G = phi_v.get_gradient(q);
                      const Tensor<2, 3, VA> S =
                        first_piola<false>(G, lambda, two_mu);
                      const VA trD = G[0][0] + G[1][1] + G[2][2];
                      const VA t   = std::min(trD, VA(0.));
                      const VA h   = length[b];
                      const VA q_visc =
                        damping.density * h *
                        (damping.linear * damping.wave_speed * (-t) +
                         damping.quadratic * h * t * t);
                      for (unsigned int i = 0; i < 3; ++i)
                        for (unsigned int j = 0; j < 3; ++j)
                          P[i][j] += damping.stiffness * S[i][j];
                      for (unsigned int d = 0; d < 3; ++d)
                        P[d][d] += q_visc;
                    }
                  // f = -int w grad(phi) : P (the sign of a force).
                  const VA factor = weighted ? -w[q] : VA(-1.);
                  for (unsigned int i = 0; i < 3; ++i)
                    for (unsigned int j = 0; j < 3; ++j)
                      P[i][j] *= factor;
                  phi.submit_gradient(P, q);
                }
              phi.integrate_scatter(dealii::EvaluationFlags::gradients, out);
              if (with_energy)
                for (unsigned int l = 0;
                     l < matrix_free.n_active_entries_per_cell_batch(b);
                     ++l)
                  batch_energy[b] += energy[l];
            }
        };
      cell_halves(cells, dst, u);
    }



    template <typename Cells>
    void
    MatrixFreeInternalForce::Data::cell_halves(const Cells      &cells,
                                               VectorType       &dst,
                                               const VectorType &u) const
    {
      const bool set_ghosts = !u.has_ghost_elements();
      if (set_ghosts)
        u.update_ghost_values();
      const unsigned int n_batches = matrix_free.n_cell_batches();
      const Range first(0, n_batches / 2), second(n_batches / 2, n_batches);
      run_in_two_halves(
        dst,
        f_second,
        [&](VectorType &out) { cells(matrix_free, out, u, first); },
        [&](VectorType &out) { cells(matrix_free, out, u, second); });
      if (set_ghosts)
        u.zero_out_ghost_values();
    }



    template <int p, bool svk>
    double
    MatrixFreeInternalForce::Data::energy(const VectorType &u) const
    {
      auto cells = [&](const unsigned int begin, const unsigned int end) {
        dealii::FEEvaluation<3, p, p + 1, 3, double, VA> phi(matrix_free);
        double                                           sum = 0;
        for (unsigned int b = begin; b < end; ++b)
          {
            phi.reinit(b);
            phi.gather_evaluate(u, dealii::EvaluationFlags::gradients);
            VA batch(0.);
            for (unsigned int q = 0; q < n_q; ++q)
              {
                VA e = energy_density<svk>(phi.get_gradient(q), lambda, mu) *
                       phi.JxW(q);
                if (weighted)
                  e *= weight[static_cast<std::size_t>(b) * n_q + q];
                batch += e;
              }
            for (unsigned int l = 0;
                 l < matrix_free.n_active_entries_per_cell_batch(b);
                 ++l)
              sum += batch[l];
          }
        return sum;
      };
      // The ghosts of u are needed on every process before the threads
      // start (MatrixFree's loops import them, these do not).
      return dealii::parallel::accumulate_from_subranges<double>(
        cells, 0u, matrix_free.n_cell_batches(), 16);
    }



    template <int p>
    std::pair<double, dealii::Point<3>>
    MatrixFreeInternalForce::Data::von_mises(const VectorType &u) const
    {
      dealii::FEEvaluation<3, p, p + 1, 3, double, VA> phi(matrix_free);
      std::pair<double, dealii::Point<3>> largest(0., dealii::Point<3>());
      unsigned int first_cell = std::numeric_limits<unsigned int>::max();
      for (unsigned int b = 0; b < matrix_free.n_cell_batches(); ++b)
        {
          phi.reinit(b);
          phi.gather_evaluate(u, dealii::EvaluationFlags::gradients);
          const unsigned int n_lanes =
            matrix_free.n_active_entries_per_cell_batch(b);
          for (unsigned int q = 0; q < n_q; ++q)
            {
              const Tensor<2, 3, VA> H = phi.get_gradient(q);
              for (unsigned int l = 0; l < n_lanes; ++l)
                {
                  if (weighted &&
                      weight[static_cast<std::size_t>(b) * n_q + q][l] < 0.5)
                    continue;
                  Tensor<2, 3> H_l;
                  for (unsigned int i = 0; i < 3; ++i)
                    for (unsigned int j = 0; j < 3; ++j)
                      H_l[i][j] = H[i][j][l];
                  const double value =
                    Materials::von_mises_stress(law.cauchy_stress(H_l));
                  // Ties go to the first cell of the DoFHandler's order,
                  // as in InternalForce.
                  const auto         cell = matrix_free.get_cell_iterator(b, l);
                  const unsigned int index = cell->active_cell_index();
                  if (value > largest.first ||
                      (value == largest.first && value > 0 &&
                       index < first_cell))
                    {
                      largest    = {value, cell->center()};
                      first_cell = index;
                    }
                }
            }
        }
      return largest;
    }



    MatrixFreeInternalForce::MatrixFreeInternalForce(
      const dealii::Mapping<3>                &mapping,
      const dealii::DoFHandler<3>             &dof_handler,
      const dealii::AffineConstraints<double> &constraints,
      const ElasticLaw                        &law,
      const Damping                           &damping,
      const WeightFunction                    &weight)
      : data(std::make_unique<Data>(law))
    {
      data->degree  = dof_handler.get_fe().degree;
      data->svk     = law.get_law() == FEParameters::Law::st_venant_kirchhoff;
      data->lambda  = law.get_lambda();
      data->mu      = law.get_mu();
      data->damping = damping;
      AssertThrow(data->degree >= 1 && data->degree <= 4,
                  dealii::ExcMessage("MatrixFreeInternalForce has kernels for "
                                     "polynomial degrees 1 to 4"));

      MatrixFree::AdditionalData additional;
      // Partitions of cells that share no dof run concurrently, so the
      // scatter needs no locks; the quadrature points are only read here
      // (the weights).
      additional.tasks_parallel_scheme =
        MatrixFree::AdditionalData::partition_partition;
      additional.mapping_update_flags = dealii::update_gradients |
                                        dealii::update_JxW_values |
                                        dealii::update_quadrature_points;
      // The Gauss rule of InternalForce.
      data->matrix_free.reinit(mapping,
                               dof_handler,
                               constraints,
                               dealii::QGauss<1>(data->degree + 1),
                               additional);
      switch (data->degree)
        {
          case 1:
            data->setup<1>(weight);
            break;
          case 2:
            data->setup<2>(weight);
            break;
          case 3:
            data->setup<3>(weight);
            break;
          default:
            data->setup<4>(weight);
        }
      data->matrix_free.initialize_dof_vector(data->u_work);
      data->v_work.reinit(data->u_work);
      data->f_work.reinit(data->u_work);
      data->f_second.reinit(data->u_work);
    }



    MatrixFreeInternalForce::~MatrixFreeInternalForce() = default;



    unsigned int
    MatrixFreeInternalForce::n_lanes()
    {
      return VA::size();
    }



    void
    MatrixFreeInternalForce::initialize_dof_vector(VectorType &v) const
    {
      data->matrix_free.initialize_dof_vector(v);
    }



    void
    MatrixFreeInternalForce::compute(const VectorType &u,
                                     const VectorType &v,
                                     VectorType       &f,
                                     double           *local_energy) const
    {
      const bool        with_energy = local_energy != nullptr;
      const Data       &d           = *data;
      const bool        damped      = d.damping.active();
      const VectorType &u_in        = d.import(u, d.u_work);
      const VectorType &v_in        = damped ? d.import(v, d.v_work) : u_in;
      if (damped && !v_in.has_ghost_elements())
        v_in.update_ghost_values();
      const bool in_place =
        f.partitioners_are_compatible(*d.matrix_free.get_vector_partitioner());
      VectorType &out = in_place ? f : d.f_work;

      // One compiled kernel per degree, law and damping.
      auto run = [&](auto degree) {
        constexpr int p = decltype(degree)::value;
        if (d.svk)
          damped ? d.force<p, true, true>(out, u_in, v_in, with_energy) :
                   d.force<p, true, false>(out, u_in, v_in, with_energy);
        else
          damped ? d.force<p, false, true>(out, u_in, v_in, with_energy) :
                   d.force<p, false, false>(out, u_in, v_in, with_energy);
      };
      switch (d.degree)
        {
          case 1:
            run(std::integral_constant<int, 1>());
            break;
          case 2:
            run(std::integral_constant<int, 2>());
            break;
          case 3:
            run(std::integral_constant<int, 3>());
            break;
          default:
            run(std::integral_constant<int, 4>());
        }

      if (with_energy)
        {
          *local_energy = 0;
          for (const double e : d.batch_energy)
            *local_energy += e;
        }
      if (!in_place)
        {
          const unsigned int n_owned = f.locally_owned_size();
          std::copy(out.begin(), out.begin() + n_owned, f.begin());
          f.zero_out_ghost_values();
        }
    }



    double
    MatrixFreeInternalForce::strain_energy(const VectorType &u) const
    {
      const Data       &d    = *data;
      const VectorType &u_in = d.import(u, d.u_work);
      const bool        set  = u_in.has_ghost_elements();
      if (!set)
        u_in.update_ghost_values();
      auto run = [&](auto degree) {
        constexpr int p = decltype(degree)::value;
        return d.svk ? d.energy<p, true>(u_in) : d.energy<p, false>(u_in);
      };
      double energy = 0;
      switch (d.degree)
        {
          case 1:
            energy = run(std::integral_constant<int, 1>());
            break;
          case 2:
            energy = run(std::integral_constant<int, 2>());
            break;
          case 3:
            energy = run(std::integral_constant<int, 3>());
            break;
          default:
            energy = run(std::integral_constant<int, 4>());
        }
      if (!set)
        u_in.zero_out_ghost_values();
      return dealii::Utilities::MPI::sum(
        energy, d.matrix_free.get_vector_partitioner()->get_mpi_communicator());
    }



    std::pair<double, dealii::Point<3>>
    MatrixFreeInternalForce::max_von_mises(const VectorType &u) const
    {
      const Data       &d    = *data;
      const VectorType &u_in = d.import(u, d.u_work);
      // Not collective: the ghosts must already be there.
      Assert(u_in.has_ghost_elements(),
             dealii::ExcMessage("max_von_mises() needs u with ghost values"));
      switch (d.degree)
        {
          case 1:
            return d.von_mises<1>(u_in);
          case 2:
            return d.von_mises<2>(u_in);
          case 3:
            return d.von_mises<3>(u_in);
          default:
            return d.von_mises<4>(u_in);
        }
    }
  } // namespace FEM
} // namespace perideal
