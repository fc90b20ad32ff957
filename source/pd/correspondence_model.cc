#include <perideal/base/huge_pages.h>
#include <perideal/base/input_error.h>
#include <perideal/materials/flanagan_taylor.h>
#include <perideal/materials/stress_measures.h>
#include <perideal/pd/correspondence_model.h>

#include <deal.II/base/memory_consumption.h>
#include <deal.II/base/parallel.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace perideal
{
  namespace PD
  {
    using dealii::SymmetricTensor;
    using dealii::Tensor;

    namespace
    {
      /** Nodes per task in the threaded node loops. */
      constexpr unsigned int grain_size = 256;

      /**
       * Two doubles in one SSE2 register (GCC/Clang vector extension). The
       * bond loops keep two of the three components of each sum in one:
       * every lane does exactly the scalar operations, so the results are
       * the scalar loop's bits, with half the arithmetic instructions and
       * few enough live registers that nothing spills.
       */
      using Pair = double __attribute__((vector_size(16)));

      inline Pair
      load_pair(const double *p)
      {
        Pair r;
        std::memcpy(&r, p, sizeof(Pair));
        return r;
      }

      inline Pair
      splat(const double a)
      {
        return Pair{a, a};
      }


      /**
       * sum_j w |Y - F xi|^2 of a family from @p ee = sum_j w |Y - xi|^2,
       * its @p F = N K^-1 (N = sum_j w Y (x) xi) and @p Kinv: F minimises
       * the sum, which with eta = Y - xi and H = F - I is
       * sum w |eta|^2 - H : (H K). Both terms are of the size of the
       * deformation, so the round-off is about 1e-16 of sum w |eta|^2 (a
       * body at rest gives 0, not 1e-16 of sum w |xi|^2 as an expansion in
       * Y would). The sum of squares is not negative, nor is the result.
       * Out of line: inlined, it costs the bond loop its registers.
       */
      __attribute__((noinline)) double
      control_family_sum(const double        ee,
                         const Tensor<2, 3> &H,
                         const Tensor<2, 3> &Kinv)
      {
        const Tensor<2, 3> K = dealii::invert(Kinv);
        return std::max(0., ee - dealii::scalar_product(H, H * K));
      }
    } // namespace



    CorrespondenceModel::CorrespondenceModel(
      NodeSet                                    nodes_in,
      const PDParameters                        &pd,
      const Materials::MaterialParameters       &mat,
      const std::vector<dealii::BoundingBox<3>> &voids)
      : nodes(std::move(nodes_in))
      , horizon(pd.horizon_for_spacing(nodes.spacing))
      , horizon_parameter(pd.horizon > 0 ? "Peridynamics/Horizon" :
                                           "Peridynamics/Horizon factor")
      , density(mat.density)
      , micromodulus(18. * mat.bulk_modulus() / (M_PI * std::pow(horizon, 4)))
      , p_wave_modulus(mat.lame_lambda() + 2. * mat.shear_modulus())
      , stabilization_modulus(pd.stabilization_coefficient * micromodulus /
                              horizon)
      , max_condition(pd.max_shape_tensor_condition)
      , material(mat.create_model())
    {
      bonds =
        find_bond_families(nodes,
                           horizon,
                           InfluenceFunction(pd.influence_function, horizon),
                           voids);
      const unsigned int n_local = nodes.n_local();
      const unsigned int n_owned = nodes.n_owned;
      Base::assign_on_huge_pages(displacement, n_local, Tensor<1, 3>());
      Base::assign_on_huge_pages(velocity, n_local, Tensor<1, 3>());
      Base::reserve_on_huge_pages(current_position, n_local);
      current_position = nodes.reference_position;
      Base::assign_on_huge_pages(force_density, n_owned, Tensor<1, 3>());
      const Tensor<2, 3> I = dealii::unit_symmetric_tensor<3>();
      Base::assign_on_huge_pages(shape_tensor_inverse, n_owned, I);
      Base::assign_on_huge_pages(displacement_gradient,
                                 n_owned,
                                 Tensor<2, 3>());
      Base::assign_on_huge_pages(deformation_gradient_rate,
                                 n_owned,
                                 Tensor<2, 3>());
      Base::assign_on_huge_pages(rotation, n_owned, I);
      Base::assign_on_huge_pages(left_stretch, n_owned, I);
      Base::assign_on_huge_pages(material_state,
                                 n_owned,
                                 Materials::MaterialState());
      Base::assign_on_huge_pages(cauchy_stress,
                                 n_owned,
                                 SymmetricTensor<2, 3>());
      Base::assign_on_huge_pages(strain_energy_density, n_owned, 0.);
      Base::assign_on_huge_pages(detached, n_local, 0);
      family_changed.assign(n_owned, 0);
      Base::assign_on_huge_pages(force_operator, n_local, Tensor<2, 3>());
    }



    bool
    CorrespondenceModel::compute_shape_tensor(
      const unsigned int i,
      double            *condition,
      const double       condition_of_interest)
    {
      const auto &X = nodes.reference_position;
      // The six entries on raw doubles (00, 11, 22, 01, 02, 12).
      double k[6] = {};
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        {
          const Tensor<1, 3> xi = X[bonds.neighbor[b]] - X[i];
          const double       w  = bonds.weight_of(b, nodes.volume);
          k[0] += w * (xi[0] * xi[0]);
          k[1] += w * (xi[1] * xi[1]);
          k[2] += w * (xi[2] * xi[2]);
          k[3] += w * (xi[0] * xi[1]);
          k[4] += w * (xi[0] * xi[2]);
          k[5] += w * (xi[1] * xi[2]);
        }
      SymmetricTensor<2, 3> K;
      for (unsigned int e = 0; e < 6; ++e)
        K.access_raw_entry(e) = k[e];
      // Gershgorin's discs bound the eigenvalues: when they already show
      // K positive definite and well enough conditioned (every node with a
      // full family), the eigenvalues are not needed.
      double lower = std::numeric_limits<double>::max(), upper = 0;
      for (unsigned int r = 0; r < 3; ++r)
        {
          const double radius =
            std::abs(K[r][(r + 1) % 3]) + std::abs(K[r][(r + 2) % 3]);
          lower = std::min(lower, K[r][r] - radius);
          upper = std::max(upper, K[r][r] + radius);
        }
      const double limit = condition ?
                             std::min(max_condition, condition_of_interest) :
                             max_condition;
      if (!(lower > 0 && upper <= limit * lower))
        {
          const std::array<double, 3> lambda = dealii::eigenvalues(K);
          if (condition)
            *condition = lambda[2] > 0 ?
                           lambda[0] / lambda[2] :
                           std::numeric_limits<double>::infinity();
          if (!(lambda[2] > 0) || lambda[0] > max_condition * lambda[2])
            return false;
        }
      else if (condition)
        *condition = upper / lower;
      shape_tensor_inverse[i] = dealii::invert(Tensor<2, 3>(K));
      return true;
    }



    void
    CorrespondenceModel::initialize()
    {
      initialize_shape_tensors();
      initialize_kinematics();
    }



    void
    CorrespondenceModel::initialize_shape_tensors()
    {
      worst_condition = {0., 0};
      // The shape tensors in parallel, each node's stable step right after
      // its K^-1 (its family's positions still in the cache), then the
      // first failure and the worst condition in node order (the same
      // message on any number of threads).
      std::vector<double> condition;
      Base::assign_on_huge_pages(condition, nodes.n_owned, 0.);
      std::vector<std::uint8_t> regular(nodes.n_owned, 0);
      Base::resize_on_huge_pages(node_time_steps, nodes.n_owned);
      dealii::parallel::apply_to_subranges(
        0u,
        nodes.n_owned,
        [&](const unsigned int begin, const unsigned int end) {
          for (unsigned int i = begin; i < end; ++i)
            {
              regular[i] =
                compute_shape_tensor(i, &condition[i], warning_condition);
              if (regular[i])
                node_time_steps[i] = node_time_step(i);
            }
        },
        grain_size);
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        if (regular[i])
          {
            if (condition[i] > warning_condition &&
                condition[i] > worst_condition.first)
              worst_condition = {condition[i], i};
          }
        else
          {
            std::ostringstream msg;
            msg << "the node at (" << nodes.reference_position[i] << ") has "
                << bonds.offset[i + 1] - bonds.offset[i]
                << " bonds that do not span three dimensions (its shape "
                   "tensor is singular or has a condition number above the "
                   "bound). A family needs at least 3 non-coplanar bonds: "
                   "increase the horizon (delta = "
                << horizon << " m, spacing " << nodes.spacing << " m).";
            throw InputError(horizon_parameter, msg.str());
          }
      update_minimum_node_time_step();
    }



    void
    CorrespondenceModel::initialize_kinematics()
    {
      compute_deformation_gradients();
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          const Tensor<2, 3> F = deformation_gradient(i);
          require(dealii::determinant(F) > 0,
                  "Initial conditions/Displacement",
                  "the initial displacement inverts the material (det F <= "
                  "0) near a node");
          Materials::polar_decomposition(F, rotation[i], left_stretch[i]);
          initial_stress(i);
          cauchy_stress[i] = dealii::symmetrize(
            rotation[i] * Tensor<2, 3>(material_state[i].stress) *
            dealii::transpose(rotation[i]));
          compute_force_operator(i);
        }
    }



    void
    CorrespondenceModel::initial_stress(const unsigned int i)
    {
      if (detached[i])
        return;
      const Tensor<1, 3> zero;
      bool               at_rest = displacement[i] == zero;
      for (unsigned int b = bonds.offset[i]; at_rest && b < bonds.offset[i + 1];
           ++b)
        at_rest = displacement[bonds.neighbor[b]] == zero;
      if (at_rest)
        return;
      // F = V R = R U: U = R^T V R.
      const Tensor<2, 3> &R = rotation[i];
      const Tensor<2, 3>  U = dealii::transpose(R) * left_stretch[i] * R;
      const Tensor<2, 3>  I = dealii::unit_symmetric_tensor<3>();
      // Sixteen steps of the midpoint rule: for a strain e the error of
      // the stress is some e^2 / 16^2 of it, below 1e-6 for e < 1.6%.
      constexpr unsigned int n_steps = 16;
      const double           ds      = 1. / n_steps;
      for (unsigned int k = 0; k < n_steps; ++k)
        {
          const Tensor<2, 3>          U_mid = I + ((k + 0.5) * ds) * (U - I);
          const SymmetricTensor<2, 3> d =
            dealii::symmetrize((U - I) * dealii::invert(U_mid));
          const SymmetricTensor<2, 3> s_old = material_state[i].stress;
          material->update_stress(d, ds, material_state[i]);
          strain_energy_density[i] += ds * dealii::determinant(U_mid) * 0.5 *
                                      ((s_old + material_state[i].stress) * d);
        }
    }



    void
    CorrespondenceModel::compute_deformation_gradients(const bool include_inert)
    {
      // F below is of the present families.
      for (const unsigned int i : changed_families)
        family_changed[i] = 0;
      changed_families.clear();
      const std::uint8_t *skip =
        include_inert || inert.empty() ? nullptr : inert.data();
      const auto *X   = nodes.reference_position.data();
      const auto *u   = displacement.data();
      const auto *v   = velocity.data();
      const auto *off = bonds.offset.data();
      const auto *nb  = bonds.neighbor.data();
      bonds.visit_weights(nodes.volume, [&](const auto weights) {
        auto chunk = [&, weights](const unsigned int begin,
                                  const unsigned int end) {
          for (unsigned int i = begin; i < end; ++i)
            {
              if (detached[i] || (skip && skip[i]))
                continue;
              // N = sum w V (u_j - u_i) (x) xi,  N' = sum w V (v_j - v_i)
              // (x) xi; row a as (N_a0, N_a1) and (N'_a0, N'_a1) in pairs,
              // (N_a2, N'_a2) in a third: nine registers for the eighteen
              // sums, so that the loop's invariants stay in registers too.
              Pair         n01[3] = {}, nd01[3] = {}, n2nd2[3] = {};
              const Pair   x01 = load_pair(&X[i][0]);
              const double x2  = X[i][2];
              // (u_i, v_i) by component.
              const Pair uv_i[3] = {Pair{u[i][0], v[i][0]},
                                    Pair{u[i][1], v[i][1]},
                                    Pair{u[i][2], v[i][2]}};
              for (unsigned int b = off[i]; b < off[i + 1]; ++b)
                {
                  const unsigned int j   = nb[b];
                  const double       w   = weights(b, j);
                  const Pair         d01 = load_pair(&X[j][0]) - x01;
                  const double       d2  = X[j][2] - x2;
                  const Pair         e01 = splat(w) * d01;
                  const Pair         e2  = splat(w * d2);
                  // (u_j - u_i, v_j - v_i) of component r.
                  const Pair YV[3] = {Pair{u[j][0], v[j][0]} - uv_i[0],
                                      Pair{u[j][1], v[j][1]} - uv_i[1],
                                      Pair{u[j][2], v[j][2]} - uv_i[2]};
                  for (unsigned int r = 0; r < 3; ++r)
                    {
                      n01[r] += splat(YV[r][0]) * e01;
                      nd01[r] += splat(YV[r][1]) * e01;
                      n2nd2[r] += YV[r] * e2;
                    }
                }
              Tensor<2, 3> N, Nd;
              for (unsigned int r = 0; r < 3; ++r)
                {
                  N[r][0]  = n01[r][0];
                  N[r][1]  = n01[r][1];
                  N[r][2]  = n2nd2[r][0];
                  Nd[r][0] = nd01[r][0];
                  Nd[r][1] = nd01[r][1];
                  Nd[r][2] = n2nd2[r][1];
                }
              displacement_gradient[i]     = N * shape_tensor_inverse[i];
              deformation_gradient_rate[i] = Nd * shape_tensor_inverse[i];
            }
        };
        dealii::parallel::apply_to_subranges(0u,
                                             nodes.n_owned,
                                             chunk,
                                             grain_size);
      });
    }



    void
    CorrespondenceModel::compute_force_operator(const unsigned int i)
    {
      if (detached[i])
        {
          force_operator[i] = Tensor<2, 3>();
          return;
        }
      // Eq. 32: first Piola-Kirchhoff stress P = J sigma F^-T = sigma cof F.
      const Tensor<2, 3> P = Tensor<2, 3>(cauchy_stress[i]) *
                             Materials::cofactor(deformation_gradient(i));
      // Stored transposed: the force loop reads B's columns as pairs.
      force_operator[i] =
        dealii::transpose(P * shape_tensor_inverse[i] -
                          stabilization_modulus * displacement_gradient[i]);
      // Blended: alpha_i B_i, formed once per node and step instead of at
      // each of the node's bonds from both ends.
      if (!weight.empty())
        force_operator[i] *= weight[i];
    }



    void
    CorrespondenceModel::update_stresses(const double dt)
    {
      auto chunk = [&](const unsigned int begin, const unsigned int end) {
        for (unsigned int i = begin; i < end; ++i)
          {
            if (detached[i] || (!inert.empty() && inert[i]))
              continue;
            const Tensor<2, 3>  F  = deformation_gradient(i);
            const Tensor<2, 3> &Fd = deformation_gradient_rate[i];
            // F' is the rate over the step that ended at F: evaluate L at
            // the step midpoint for a second-order update.
            const Tensor<2, 3> F_mid = F - 0.5 * dt * Fd;
            const Tensor<2, 3> L     = Fd * dealii::invert(F_mid);

            const SymmetricTensor<2, 3> s_old = material_state[i].stress;
            const SymmetricTensor<2, 3> d = Materials::flanagan_taylor_update(
              L, dt, rotation[i], left_stretch[i]);
            material->update_stress(d, dt, material_state[i]);
            strain_energy_density[i] +=
              dt * dealii::determinant(F_mid) * 0.5 *
              ((s_old + material_state[i].stress) * d);

            // Eq. 27: back to the global frame.
            const Tensor<2, 3> &R = rotation[i];
            cauchy_stress[i] =
              dealii::symmetrize(R * Tensor<2, 3>(material_state[i].stress) *
                                 dealii::transpose(R));
            compute_force_operator(i);
          }
      };
      dealii::parallel::apply_to_subranges(0u,
                                           nodes.n_owned,
                                           chunk,
                                           grain_size);
    }



    void
    CorrespondenceModel::compute_force_densities()
    {
      if (weight.empty())
        compute_force_densities_impl<false, false>(nullptr);
      else
        compute_force_densities_impl<true, false>(nullptr);
    }



    void
    CorrespondenceModel::compute_force_densities(
      std::vector<double> &family_sums)
    {
      family_sums.resize(nodes.n_owned);
      if (weight.empty())
        compute_force_densities_impl<false, true>(family_sums.data());
      else
        compute_force_densities_impl<true, true>(family_sums.data());
    }



    template <bool blended, bool with_energy>
    void
    CorrespondenceModel::compute_force_densities_impl(double *family_sums)
    {
      const auto   *X     = nodes.reference_position.data();
      const auto   *u     = displacement.data();
      const auto   *off   = bonds.offset.data();
      const auto   *nb    = bonds.neighbor.data();
      const auto   *B     = force_operator.data();
      const double  g     = stabilization_modulus;
      const double *alpha = blended ? weight.data() : nullptr;
      bonds.visit_weights(nodes.volume, [&](const auto weights) {
        auto chunk = [&, weights](const unsigned int begin,
                                  const unsigned int end) {
          for (unsigned int i = begin; i < end; ++i)
            {
              // A detached node has no intact bond: every term below would
              // be +-0, and the sums +0.
              if (detached[i])
                {
                  if (with_energy)
                    family_sums[i] = 0;
                  force_density[i] = Tensor<1, 3>();
                  continue;
                }
              // Components 0 and 1 in a pair, 2 alone. Each bond adds
              // w [(alpha_i B_i + alpha_j B_j) xi + (alpha_i + alpha_j) g
              // eta], eta = u_j - u_i,
              // term for term the negative of what it adds to j: the pair
              // forces cancel exactly and momentum is conserved to round-off
              // of the node sums.
              Pair         f01 = {};
              double       f2  = 0;
              const Pair   x01 = load_pair(&X[i][0]), u01 = load_pair(&u[i][0]);
              const double x2 = X[i][2], u2 = u[i][2];
              const double ai = blended ? alpha[i] : 1.;
              // A bond between two nodes of weight 0 adds exactly zero.
              const bool weightless = blended && ai == 0;
              // alpha_i B_i^T by columns of B_i (rows of the stored B^T,
              // which holds alpha_i B_i when blended).
              const double *Bi  = &B[i][0][0];
              const Pair    bi0 = load_pair(Bi), bi1 = load_pair(Bi + 3),
                         bi2    = load_pair(Bi + 6);
              const double bi20 = Bi[2], bi21 = Bi[5], bi22 = Bi[8];
              // sum_j w |eta|^2 for control_family_sum().
              Pair   ee01 = {};
              double ee2  = 0;
              for (unsigned int b = off[i]; b < off[i + 1]; ++b)
                {
                  const unsigned int j  = nb[b];
                  const double       w  = weights(b, j);
                  const double       aj = blended ? alpha[j] : 1.;
                  if (weightless && aj == 0)
                    continue;
                  // B^T: row c holds column c of B_j.
                  const double *Bj  = &B[j][0][0];
                  const Pair    d01 = load_pair(&X[j][0]) - x01;
                  const double  d0 = d01[0], d1 = d01[1];
                  const double  d2    = X[j][2] - x2;
                  const Pair    eta01 = load_pair(&u[j][0]) - u01;
                  const double  eta2  = u[j][2] - u2;
                  const double  gy    = (ai + aj) * g;
                  // ((B_a0 xi_0 + B_a1 xi_1) + B_a2 xi_2) + gy eta_a.
                  const Pair g01 = ((bi0 + load_pair(Bj)) * splat(d0) +
                                    (bi1 + load_pair(Bj + 3)) * splat(d1) +
                                    (bi2 + load_pair(Bj + 6)) * splat(d2)) +
                                   splat(gy) * eta01;
                  const double g2 = (bi20 + Bj[2]) * d0 + (bi21 + Bj[5]) * d1 +
                                    (bi22 + Bj[8]) * d2 + gy * eta2;
                  f01 += splat(w) * g01;
                  f2 += w * g2;
                  if (with_energy)
                    {
                      ee01 += splat(w) * (eta01 * eta01);
                      ee2 += w * (eta2 * eta2);
                    }
                }
              if (with_energy)
                family_sums[i] = control_family_sum((ee01[0] + ee01[1]) + ee2,
                                                    displacement_gradient[i],
                                                    shape_tensor_inverse[i]);
              force_density[i][0] = f01[0];
              force_density[i][1] = f01[1];
              force_density[i][2] = f2;
            }
        };
        dealii::parallel::apply_to_subranges(0u,
                                             nodes.n_owned,
                                             chunk,
                                             grain_size);
      });
      // Where bonds broke after F, F is not the minimiser of the present
      // family's sum: those sums bond by bond, on the threads (a step of
      // heavy fracture lists thousands of nodes).
      if (with_energy)
        dealii::parallel::apply_to_subranges(
          std::size_t(0),
          changed_families.size(),
          [&](const std::size_t begin, const std::size_t end) {
            for (std::size_t k = begin; k < end; ++k)
              {
                const unsigned int i = changed_families[k];
                family_sums[i] = detached[i] ? 0. : control_family_sum_of(i);
              }
          },
          16);
    }



    double
    CorrespondenceModel::control_family_sum_of(const unsigned int i) const
    {
      const auto &X   = nodes.reference_position;
      double      sum = 0;
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        {
          const unsigned int j = bonds.neighbor[b];
          const Tensor<1, 3> z = (displacement[j] - displacement[i]) -
                                 displacement_gradient[i] * (X[j] - X[i]);
          sum += bonds.weight_of(b, nodes.volume) * z.norm_square();
        }
      return sum;
    }



    void
    CorrespondenceModel::recompute_node_time_steps()
    {
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        node_time_steps[i] = detached[i] ?
                               std::numeric_limits<double>::infinity() :
                               node_time_step(i);
      update_minimum_node_time_step();
    }



    unsigned int
    CorrespondenceModel::update_after_bond_breaking(
      std::vector<unsigned int> queue)
    {
      unsigned int n_detached = 0;
      const bool   any        = !queue.empty();
      // The nodes whose family changes, for the control energy's sums.
      const auto note_change = [this](const unsigned int i) {
        if (!family_changed[i])
          {
            family_changed[i] = 1;
            changed_families.push_back(i);
          }
      };
      for (const unsigned int i : queue)
        note_change(i);
      // K^-1 of node i's present family, then the force operator and the
      // stable step, which use it; false if the family is too poor.
      auto refresh = [this](const unsigned int i) {
        if (!compute_shape_tensor(i))
          return false;
        compute_force_operator(i);
        node_time_steps[i] = node_time_step(i);
        return true;
      };
      // The new K^-1, B and stable step of every queued node first, on
      // the threads (each node's own data only). The nodes whose family
      // has become too poor stay queued and detach below, one by one,
      // which queues the neighbours that lose a bond to them again.
      {
        std::vector<std::uint8_t> poor(queue.size(), 0);
        dealii::parallel::apply_to_subranges(
          std::size_t(0),
          queue.size(),
          [&](const std::size_t begin, const std::size_t end) {
            for (std::size_t k = begin; k < end; ++k)
              {
                const unsigned int i = queue[k];
                poor[k]              = !detached[i] && !refresh(i);
              }
          },
          16);
        std::size_t n_poor = 0;
        for (std::size_t k = 0; k < queue.size(); ++k)
          if (poor[k])
            queue[n_poor++] = queue[k];
        queue.resize(n_poor);
      }
      while (!queue.empty())
        {
          const unsigned int i = queue.back();
          queue.pop_back();
          if (detached[i])
            continue;
          if (refresh(i))
            continue;
          // The family no longer spans 3D: the node flies free.
          detached[i] = 1;
          ++n_detached;
          for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
            if (bonds.intact[b])
              {
                bonds.break_bond(i, b, nodes.n_owned);
                if (bonds.neighbor[b] < nodes.n_owned)
                  {
                    queue.push_back(bonds.neighbor[b]);
                    note_change(bonds.neighbor[b]);
                  }
              }
          force_operator[i]        = Tensor<2, 3>();
          cauchy_stress[i]         = SymmetricTensor<2, 3>();
          material_state[i].stress = SymmetricTensor<2, 3>();
          node_time_steps[i]       = std::numeric_limits<double>::infinity();
        }
      if (any)
        update_minimum_node_time_step();
      return n_detached;
    }



    double
    CorrespondenceModel::node_time_step(const unsigned int i) const
    {
      if (detached[i])
        return std::numeric_limits<double>::infinity();
      const auto         &X    = nodes.reference_position;
      const Tensor<2, 3> &Kinv = shape_tensor_inverse[i];
      double              gain = 0, family = 0;
      // |K^-1 xi| on raw doubles, in the order of Tensor's products.
      const double k00 = Kinv[0][0], k01 = Kinv[0][1], k02 = Kinv[0][2],
                   k10 = Kinv[1][0], k11 = Kinv[1][1], k12 = Kinv[1][2],
                   k20 = Kinv[2][0], k21 = Kinv[2][1], k22 = Kinv[2][2];
      const double x0 = X[i][0], x1 = X[i][1], x2 = X[i][2];
      bonds.visit_weights(nodes.volume, [&](const auto weights) {
        for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
          if (bonds.intact[b])
            {
              const unsigned int j  = bonds.neighbor[b];
              const double       wV = weights(b, j);
              const double       d0 = X[j][0] - x0, d1 = X[j][1] - x1,
                           d2 = X[j][2] - x2;
              const double g0 = k00 * d0 + k01 * d1 + k02 * d2;
              const double g1 = k10 * d0 + k11 * d1 + k12 * d2;
              const double g2 = k20 * d0 + k21 * d1 + k22 * d2;
              gain += wV * std::sqrt(g0 * g0 + g1 * g1 + g2 * g2);
              family += wV;
            }
      });
      const double omega2 =
        4. * (p_wave_modulus * gain * gain + stabilization_modulus * family) /
        density;
      return omega2 > 0 ? 2. / std::sqrt(omega2) :
                          std::numeric_limits<double>::infinity();
    }



    void
    CorrespondenceModel::update_minimum_node_time_step()
    {
      min_node_time_step = std::numeric_limits<double>::infinity();
      for (const double dt : node_time_steps)
        min_node_time_step = std::min(min_node_time_step, dt);
    }



    SymmetricTensor<2, 3>
    CorrespondenceModel::lagrangian_strain(const unsigned int i) const
    {
      // The six independent entries of (F^T F - I)/2 = (H + H^T + H^T H)/2
      // alone (the failure check forms E at every node and step), from H
      // without the identity.
      const Tensor<2, 3>   &H = displacement_gradient[i];
      SymmetricTensor<2, 3> E;
      for (unsigned int a = 0; a < 3; ++a)
        for (unsigned int b = a; b < 3; ++b)
          E[a][b] =
            0.5 * ((H[a][b] + H[b][a]) +
                   (H[0][a] * H[0][b] + H[1][a] * H[1][b] + H[2][a] * H[2][b]));
      return E;
    }



    double
    CorrespondenceModel::damage(const unsigned int i) const
    {
      const double all = bonds.family_volume[i];
      // A detached node has no intact bond: the sum below would be +0.
      if (!(all > 0) || detached[i])
        return 1.;
      // The status as a factor, not a branch: a family half broken would
      // mispredict every other bond. V * 1 = V and V * 0 = +0, so the sum
      // is that of the intact weights to the bit.
      const unsigned int begin = bonds.offset[i], end = bonds.offset[i + 1];
      double             intact = 0;
      if (bonds.per_bond_weights)
        for (unsigned int b = begin; b < end; ++b)
          intact += bonds.weight[b];
      else
        for (unsigned int b = begin; b < end; ++b)
          intact += nodes.volume[bonds.neighbor[b]] * bonds.intact[b];
      return 1. - intact / all;
    }



    bool
    CorrespondenceModel::is_damaged(const unsigned int i) const
    {
      // With the status as the weight, a node is damaged if and only if
      // a bond of it is broken (every V_j > 0), and an empty family has
      // damage 1: a scan of the status bytes, without the volumes.
      if (bonds.per_bond_weights)
        return damage(i) > 0;
      if (!(bonds.family_volume[i] > 0) || detached[i])
        return true;
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        if (bonds.intact[b] == 0)
          return true;
      return false;
    }



    double
    CorrespondenceModel::stabilization_energy(
      const std::vector<double> *family_sums) const
    {
      if (stabilization_modulus == 0)
        return 0;
      // The sum over each family on threads, the sum over the nodes in
      // their order: the same figure as a serial loop, on any number of
      // threads.
      if (family_sums != nullptr)
        {
          double e = 0;
          for (unsigned int i = 0; i < nodes.n_owned; ++i)
            e += (weight.empty() ? 1. : weight[i]) * nodes.volume[i] *
                 (*family_sums)[i];
          return 0.5 * stabilization_modulus * e;
        }
      std::vector<double> family_sum(nodes.n_owned);
      auto chunk = [&](const unsigned int begin, const unsigned int end) {
        for (unsigned int i = begin; i < end; ++i)
          family_sum[i] = control_family_sum_of(i);
      };
      dealii::parallel::apply_to_subranges(0u,
                                           nodes.n_owned,
                                           chunk,
                                           grain_size);
      double e = 0;
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        e +=
          (weight.empty() ? 1. : weight[i]) * nodes.volume[i] * family_sum[i];
      return 0.5 * stabilization_modulus * e;
    }



    std::size_t
    CorrespondenceModel::memory_consumption() const
    {
      using dealii::MemoryConsumption::memory_consumption;
      return memory_consumption(nodes.reference_position) +
             memory_consumption(nodes.volume) +
             memory_consumption(nodes.global_id) +
             memory_consumption(bonds.offset) +
             memory_consumption(bonds.neighbor) +
             memory_consumption(bonds.weight) +
             memory_consumption(bonds.intact) +
             memory_consumption(bonds.family_volume) +
             memory_consumption(displacement) + memory_consumption(velocity) +
             memory_consumption(current_position) +
             memory_consumption(force_density) +
             memory_consumption(shape_tensor_inverse) +
             memory_consumption(displacement_gradient) +
             memory_consumption(deformation_gradient_rate) +
             memory_consumption(rotation) + memory_consumption(left_stretch) +
             material_state.size() * sizeof(Materials::MaterialState) +
             memory_consumption(cauchy_stress) +
             memory_consumption(strain_energy_density) +
             memory_consumption(detached) + memory_consumption(force_operator) +
             memory_consumption(family_changed) +
             memory_consumption(changed_families);
    }



    double
    CorrespondenceModel::bond_stiffness_time_step() const
    {
      const auto &X   = nodes.reference_position;
      double      dt2 = std::numeric_limits<double>::max();
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          double sum = 0;
          for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
            {
              const unsigned int j = bonds.neighbor[b];
              sum += nodes.volume[j] * micromodulus / X[i].distance(X[j]);
            }
          if (sum > 0)
            dt2 = std::min(dt2, 2. * density / sum);
        }
      return std::sqrt(dt2);
    }
  } // namespace PD
} // namespace perideal
