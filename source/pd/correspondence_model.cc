#include <perideal/base/input_error.h>
#include <perideal/materials/flanagan_taylor.h>
#include <perideal/pd/correspondence_model.h>

#include <deal.II/base/memory_consumption.h>
#include <deal.II/base/parallel.h>

#include <cmath>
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
    } // namespace



    CorrespondenceModel::CorrespondenceModel(
      NodeSet                                    nodes_in,
      const PDParameters                        &pd,
      const Materials::MaterialParameters       &mat,
      const std::vector<dealii::BoundingBox<3>> &voids)
      : nodes(std::move(nodes_in))
      , horizon(pd.horizon_for_spacing(nodes.spacing))
      , density(mat.density)
      , micromodulus(18. * mat.bulk_modulus() / (M_PI * std::pow(horizon, 4)))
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
      displacement.assign(n_local, Tensor<1, 3>());
      velocity.assign(n_local, Tensor<1, 3>());
      current_position = nodes.reference_position;
      force_density.assign(n_owned, Tensor<1, 3>());
      const Tensor<2, 3> I = dealii::unit_symmetric_tensor<3>();
      shape_tensor_inverse.assign(n_owned, I);
      deformation_gradient.assign(n_owned, I);
      deformation_gradient_rate.assign(n_owned, Tensor<2, 3>());
      rotation.assign(n_owned, I);
      left_stretch.assign(n_owned, I);
      material_state.assign(n_owned, Materials::MaterialState());
      cauchy_stress.assign(n_owned, SymmetricTensor<2, 3>());
      strain_energy_density.assign(n_owned, 0.);
      detached.assign(n_local, 0);
      force_operator.assign(n_local, Tensor<2, 3>());
    }



    bool
    CorrespondenceModel::compute_shape_tensor(const unsigned int i)
    {
      const auto           &X = nodes.reference_position;
      SymmetricTensor<2, 3> K;
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        {
          const Tensor<1, 3> xi = X[bonds.neighbor[b]] - X[i];
          K +=
            bonds.weight[b] * dealii::symmetrize(dealii::outer_product(xi, xi));
        }
      const std::array<double, 3> lambda = dealii::eigenvalues(K);
      if (!(lambda[2] > 0) || lambda[0] > max_condition * lambda[2])
        return false;
      shape_tensor_inverse[i] = dealii::invert(Tensor<2, 3>(K));
      return true;
    }



    void
    CorrespondenceModel::initialize()
    {
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        if (!compute_shape_tensor(i))
          {
            std::ostringstream msg;
            msg << "the node at (" << nodes.reference_position[i] << ") has "
                << bonds.offset[i + 1] - bonds.offset[i]
                << " bonds that do not span three dimensions (its shape "
                   "tensor is singular or has a condition number above the "
                   "bound). A family needs at least 3 non-coplanar bonds: "
                   "increase the horizon (delta = "
                << horizon << " m, spacing " << nodes.spacing << " m).";
            throw InputError("Peridynamics/Horizon factor", msg.str());
          }
      compute_deformation_gradients();
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        {
          require(dealii::determinant(deformation_gradient[i]) > 0,
                  "Initial conditions/Displacement",
                  "the initial displacement inverts the material (det F <= "
                  "0) near a node");
          Materials::polar_decomposition(deformation_gradient[i],
                                         rotation[i],
                                         left_stretch[i]);
          cauchy_stress[i] = dealii::symmetrize(
            rotation[i] * Tensor<2, 3>(material_state[i].stress) *
            dealii::transpose(rotation[i]));
          compute_force_operator(i);
        }
    }



    void
    CorrespondenceModel::compute_deformation_gradients()
    {
      const auto *X   = nodes.reference_position.data();
      const auto *y   = current_position.data();
      const auto *v   = velocity.data();
      const auto *off = bonds.offset.data();
      const auto *nb  = bonds.neighbor.data();
      const auto *wgt = bonds.weight.data();
      auto chunk      = [&](const unsigned int begin, const unsigned int end) {
        for (unsigned int i = begin; i < end; ++i)
          {
            if (detached[i])
              continue;
            // N = sum w V Y (x) xi,  N' = sum w V (v_j - v_i) (x) xi
            double       n[9] = {}, nd[9] = {};
            const double xi0 = X[i][0], xi1 = X[i][1], xi2 = X[i][2];
            const double yi0 = y[i][0], yi1 = y[i][1], yi2 = y[i][2];
            const double vi0 = v[i][0], vi1 = v[i][1], vi2 = v[i][2];
            for (unsigned int b = off[i]; b < off[i + 1]; ++b)
              {
                const unsigned int j  = nb[b];
                const double       w  = wgt[b];
                const double       e0 = w * (X[j][0] - xi0);
                const double       e1 = w * (X[j][1] - xi1);
                const double       e2 = w * (X[j][2] - xi2);
                const double       Y0 = y[j][0] - yi0, Y1 = y[j][1] - yi1,
                             Y2 = y[j][2] - yi2;
                const double V0 = v[j][0] - vi0, V1 = v[j][1] - vi1,
                             V2 = v[j][2] - vi2;
                n[0] += Y0 * e0;
                n[1] += Y0 * e1;
                n[2] += Y0 * e2;
                n[3] += Y1 * e0;
                n[4] += Y1 * e1;
                n[5] += Y1 * e2;
                n[6] += Y2 * e0;
                n[7] += Y2 * e1;
                n[8] += Y2 * e2;
                nd[0] += V0 * e0;
                nd[1] += V0 * e1;
                nd[2] += V0 * e2;
                nd[3] += V1 * e0;
                nd[4] += V1 * e1;
                nd[5] += V1 * e2;
                nd[6] += V2 * e0;
                nd[7] += V2 * e1;
                nd[8] += V2 * e2;
              }
            Tensor<2, 3> N, Nd;
            for (unsigned int a = 0; a < 3; ++a)
              for (unsigned int c = 0; c < 3; ++c)
                {
                  N[a][c]  = n[3 * a + c];
                  Nd[a][c] = nd[3 * a + c];
                }
            deformation_gradient[i]      = N * shape_tensor_inverse[i];
            deformation_gradient_rate[i] = Nd * shape_tensor_inverse[i];
          }
      };
      dealii::parallel::apply_to_subranges(0u,
                                           nodes.n_owned,
                                           chunk,
                                           grain_size);
    }



    void
    CorrespondenceModel::compute_force_operator(const unsigned int i)
    {
      if (detached[i])
        {
          force_operator[i] = Tensor<2, 3>();
          return;
        }
      const Tensor<2, 3> &F = deformation_gradient[i];
      // Eq. 32: first Piola-Kirchhoff stress P = J sigma F^-T.
      const Tensor<2, 3> P = dealii::determinant(F) *
                             Tensor<2, 3>(cauchy_stress[i]) *
                             dealii::transpose(dealii::invert(F));
      force_operator[i] =
        P * shape_tensor_inverse[i] - stabilization_modulus * F;
    }



    void
    CorrespondenceModel::update_stresses(const double dt)
    {
      auto chunk = [&](const unsigned int begin, const unsigned int end) {
        for (unsigned int i = begin; i < end; ++i)
          {
            if (detached[i])
              continue;
            const Tensor<2, 3> &F  = deformation_gradient[i];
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
      const auto  *X   = nodes.reference_position.data();
      const auto  *y   = current_position.data();
      const auto  *off = bonds.offset.data();
      const auto  *nb  = bonds.neighbor.data();
      const auto  *wgt = bonds.weight.data();
      const auto  *B   = force_operator.data();
      const double g   = stabilization_modulus;
      // Blended: alpha_i T_i<xi> - alpha_j T_j<-xi>, i.e. B_i, B_j scaled
      // by their weights and the control term by alpha_i + alpha_j.
      const double *alpha = blended ? weight.data() : nullptr;
      auto chunk = [&](const unsigned int begin, const unsigned int end) {
        for (unsigned int i = begin; i < end; ++i)
          {
            double              f0 = 0, f1 = 0, f2 = 0;
            const double        xi0 = X[i][0], xi1 = X[i][1], xi2 = X[i][2];
            const double        yi0 = y[i][0], yi1 = y[i][1], yi2 = y[i][2];
            const double        ai     = blended ? alpha[i] : 1.;
            const Tensor<2, 3> &Bi     = B[i];
            const Tensor<2, 3> &Fi     = deformation_gradient[i];
            double              energy = 0;
            const double        b00 = ai * Bi[0][0], b01 = ai * Bi[0][1],
                         b02 = ai * Bi[0][2], b10 = ai * Bi[1][0],
                         b11 = ai * Bi[1][1], b12 = ai * Bi[1][2],
                         b20 = ai * Bi[2][0], b21 = ai * Bi[2][1],
                         b22 = ai * Bi[2][2];
            for (unsigned int b = off[i]; b < off[i + 1]; ++b)
              {
                const unsigned int  j  = nb[b];
                const double        aj = blended ? alpha[j] : 1.;
                const double        w  = wgt[b];
                const Tensor<2, 3> &Bj = B[j];
                const double        e0 = X[j][0] - xi0, e1 = X[j][1] - xi1,
                             e2 = X[j][2] - xi2;
                const double Y0 = y[j][0] - yi0, Y1 = y[j][1] - yi1,
                             Y2 = y[j][2] - yi2;
                const double gy = (ai + aj) * g;
                f0 +=
                  w * ((b00 + aj * Bj[0][0]) * e0 + (b01 + aj * Bj[0][1]) * e1 +
                       (b02 + aj * Bj[0][2]) * e2 + gy * Y0);
                f1 +=
                  w * ((b10 + aj * Bj[1][0]) * e0 + (b11 + aj * Bj[1][1]) * e1 +
                       (b12 + aj * Bj[1][2]) * e2 + gy * Y1);
                f2 +=
                  w * ((b20 + aj * Bj[2][0]) * e0 + (b21 + aj * Bj[2][1]) * e1 +
                       (b22 + aj * Bj[2][2]) * e2 + gy * Y2);
                if (with_energy)
                  {
                    // z = Y - F_i xi, as in stabilization_energy().
                    const double z0 =
                      Y0 - (Fi[0][0] * e0 + Fi[0][1] * e1 + Fi[0][2] * e2);
                    const double z1 =
                      Y1 - (Fi[1][0] * e0 + Fi[1][1] * e1 + Fi[1][2] * e2);
                    const double z2 =
                      Y2 - (Fi[2][0] * e0 + Fi[2][1] * e1 + Fi[2][2] * e2);
                    energy += w * (z0 * z0 + z1 * z1 + z2 * z2);
                  }
              }
            if (with_energy)
              family_sums[i] = energy;
            force_density[i][0] = f0;
            force_density[i][1] = f1;
            force_density[i][2] = f2;
          }
      };
      dealii::parallel::apply_to_subranges(0u,
                                           nodes.n_owned,
                                           chunk,
                                           grain_size);
    }



    unsigned int
    CorrespondenceModel::update_after_bond_breaking(
      std::vector<unsigned int> queue)
    {
      unsigned int n_detached = 0;
      while (!queue.empty())
        {
          const unsigned int i = queue.back();
          queue.pop_back();
          if (detached[i])
            continue;
          if (compute_shape_tensor(i))
            {
              // The force state uses the new family's K^-1.
              compute_force_operator(i);
              continue;
            }
          // The family no longer spans 3D: the node flies free.
          detached[i] = 1;
          ++n_detached;
          for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
            if (bonds.intact[b])
              {
                bonds.break_bond(b);
                if (bonds.neighbor[b] < nodes.n_owned)
                  queue.push_back(bonds.neighbor[b]);
              }
          force_operator[i]        = Tensor<2, 3>();
          cauchy_stress[i]         = SymmetricTensor<2, 3>();
          material_state[i].stress = SymmetricTensor<2, 3>();
        }
      return n_detached;
    }



    SymmetricTensor<2, 3>
    CorrespondenceModel::lagrangian_strain(const unsigned int i) const
    {
      const Tensor<2, 3> &F = deformation_gradient[i];
      return 0.5 * (dealii::symmetrize(dealii::transpose(F) * F) -
                    dealii::unit_symmetric_tensor<3>());
    }



    double
    CorrespondenceModel::damage(const unsigned int i) const
    {
      double intact = 0, all = 0;
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        {
          intact += bonds.weight[b];
          all += bonds.influence_volume[b];
        }
      return all > 0 ? 1. - intact / all : 1.;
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
      const auto         &X = nodes.reference_position;
      std::vector<double> family_sum;
      if (family_sums != nullptr)
        {
          double e = 0;
          for (unsigned int i = 0; i < nodes.n_owned; ++i)
            e += (weight.empty() ? 1. : weight[i]) * nodes.volume[i] *
                 (*family_sums)[i];
          return 0.5 * stabilization_modulus * e;
        }
      family_sum.resize(nodes.n_owned);
      auto chunk = [&](const unsigned int begin, const unsigned int end) {
        for (unsigned int i = begin; i < end; ++i)
          {
            double sum = 0;
            for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
              {
                const unsigned int j = bonds.neighbor[b];
                const Tensor<1, 3> z =
                  (current_position[j] - current_position[i]) -
                  deformation_gradient[i] * (X[j] - X[i]);
                sum += bonds.weight[b] * z.norm_square();
              }
            family_sum[i] = sum;
          }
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
             memory_consumption(bonds.influence_volume) +
             memory_consumption(bonds.weight) +
             memory_consumption(bonds.intact) +
             memory_consumption(bonds.reverse) +
             memory_consumption(displacement) + memory_consumption(velocity) +
             memory_consumption(current_position) +
             memory_consumption(force_density) +
             memory_consumption(shape_tensor_inverse) +
             memory_consumption(deformation_gradient) +
             memory_consumption(deformation_gradient_rate) +
             memory_consumption(rotation) + memory_consumption(left_stretch) +
             material_state.size() * sizeof(Materials::MaterialState) +
             memory_consumption(cauchy_stress) +
             memory_consumption(strain_energy_density) +
             memory_consumption(detached) + memory_consumption(force_operator);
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
