#ifndef perideal_pd_correspondence_model_h
#define perideal_pd_correspondence_model_h

#include <perideal/materials/material_model.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/pd/bond_families.h>
#include <perideal/pd/node_set.h>
#include <perideal/pd/pd_parameters.h>

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <memory>
#include <string>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * The non-ordinary state-based ("correspondence") peridynamic body of
     * Warren et al. (2009): nodes, bond families, kinematics, the objective
     * stress update and the force state. The time loop owns the order of
     * the calls; each equation of the paper is one function here.
     *
     * Kinematic fields (displacement, velocity, current position) are
     * public so that the time integrator and, later, the coupling can
     * write them; they cover local nodes (owned and ghost).
     */
    class CorrespondenceModel
    {
    public:
      /** The body of @p nodes; pairs across one of the @p voids (the
       * scene's notches) are not bonds, see find_bond_families(). */
      CorrespondenceModel(
        NodeSet                                    nodes,
        const PDParameters                        &pd_parameters,
        const Materials::MaterialParameters       &material,
        const std::vector<dealii::BoundingBox<3>> &voids = {});

      /**
       * initialize_shape_tensors(), then initialize_kinematics().
       */
      void
      initialize();

      /**
       * Shape tensors of all nodes and their stable steps (throws an
       * InputError naming the horizon if a family does not span 3D). They
       * depend on the bonds alone: once at set-up, and again only where
       * bonds break.
       */
      void
      initialize_shape_tensors();

      /**
       * F from the current (initial) displacement (throws an InputError
       * if it inverts the material), R and V from its polar
       * decomposition, the stress of the initial displacement
       * (initial_stress()), and the force operators of the stress.
       * Needs the shape tensors.
       */
      void
      initialize_kinematics();

      /** Eq. 13: K_i = sum_j mu w V_j xi (x) xi, and its inverse.
       * Returns false if K_i is singular or too ill-conditioned. With
       * @p condition, its condition number is stored there where it may
       * exceed @p condition_of_interest, and a bound below that elsewhere
       * (Gershgorin's discs spare the eigenvalues). */
      bool
      compute_shape_tensor(const unsigned int i,
                           double            *condition             = nullptr,
                           const double       condition_of_interest = 0);

      /** Shape tensor condition number above which a node counts as
       * nearly singular at start-up (a warning, not an error). */
      static constexpr double warning_condition = 100;

      /** The largest shape tensor condition number at start-up among this
       * process's nodes where it exceeds warning_condition (else 0), and
       * the node. */
      std::pair<double, unsigned int>
      worst_conditioned_node() const
      {
        return worst_condition;
      }

      /**
       * Eq. 14: F and F' of every owned node from displacements and
       * velocities; without @p include_inert, not at the inert nodes.
       * With the shape tensor of the present family, sum_j w Y (x) xi K^-1
       * = I + sum_j w (u_j - u_i) (x) xi K^-1: H = F - I is summed from
       * displacement differences, which keep their digits at any
       * amplitude.
       */
      void
      compute_deformation_gradients(const bool include_inert = true);

      /**
       * Eq. 15-27 and the constitutive model: for every owned node, the
       * velocity gradient L = F' F_mid^-1 at the step midpoint, the
       * Flanagan-Taylor update of R and V, the unrotated stress update,
       * the rotation back to the Cauchy stress, P = J sigma F^-T (eq. 32)
       * and the force operator; also accumulates the stress work.
       */
      void
      update_stresses(const double dt);

      /**
       * Eq. 10 with eq. 32: the force density
       * f_i = sum_j (T_i<xi_ij> - T_j<xi_ji>) V_j with
       * T_i<xi> = mu w [P_i K_i^-1 xi + C_s (c/delta) (Y - F_i xi)].
       */
      void
      compute_force_densities();

      /** The same, and per owned node the family sum
       * sum_j mu w V_j |Y - F_i xi|^2 of stabilization_energy() into
       * @p family_sums. F minimises the sum over the family it was
       * computed from, which gives it as sum_j w |eta|^2 - H : (H K) with
       * eta = u_j - u_i and H = F - I: one accumulation per bond in the
       * pass of the forces instead of an evaluation of Y - F xi. At the
       * nodes whose family
       * changed since compute_deformation_gradients(), the sum is taken
       * bond by bond. */
      void
      compute_force_densities(std::vector<double> &family_sums);

      /**
       * After bonds broke: recompute K of the listed nodes (each listed
       * once; on the threads) and detach the nodes whose families no
       * longer span 3D (their remaining bonds break, which may detach more
       * nodes). Returns the number of newly detached nodes.
       */
      unsigned int
      update_after_bond_breaking(std::vector<unsigned int> nodes_with_breaks);

      /** After a restart replaced K^-1, the bonds and the detached flags:
       * every node's stable step from its family again. */
      void
      recompute_node_time_steps();

      /** Lagrangian strain E = (F^T F - I)/2 of node @p i. */
      dealii::SymmetricTensor<2, 3>
      lagrangian_strain(const unsigned int i) const;

      /** Damage phi_i = 1 - sum mu w V / sum w V. */
      double
      damage(const unsigned int i) const;

      /** Whether damage(i) > 0, without summing the weights where the
       * bond status is the weight. */
      bool
      is_damaged(const unsigned int i) const;

      /**
       * Stable step bound of Silling & Askari (2005):
       * min_i sqrt(2 rho / sum_j V_j c / |xi_ij|).
       */
      double
      bond_stiffness_time_step() const;

      /**
       * The stable step of node i as its own family sets it, 2 / omega_i
       * with omega_i^2 = 4 (M a_i^2 + g sum_j w V_j) / rho, where
       * a_i = sum_j w V_j |K_i^-1 xi_ij| is the gain from bond
       * displacements to F_i, M the P-wave modulus and g the control
       * modulus: a row-sum bound of the linearised force operator with the
       * neighbours' families taken like node i's. A family that breaks
       * grows K_i^-1 and with it a_i, so this follows what the bond bound
       * cannot: the correspondence stiffness of a depleted family.
       * Infinite for a detached node.
       */
      double
      node_time_step(const unsigned int i) const;

      /** The smallest node_time_step() of this process's nodes, kept up
       * to date by initialize_shape_tensors() and
       * update_after_bond_breaking(). */
      double
      minimum_node_time_step() const
      {
        return min_node_time_step;
      }

      /**
       * Energy of the zero-energy-mode control,
       * W = C_s c / (2 delta) sum_i V_i sum_j mu w V_j |Y - F_i xi|^2: its
       * negative gradient is the control force (F minimises the sum, so
       * F's own variation drops out). With @p family_sums (from
       * compute_force_densities() of the current configuration), the sums
       * over the families are taken from there.
       */
      double
      stabilization_energy(
        const std::vector<double> *family_sums = nullptr) const;

      /** Bytes held by the nodes, bonds and per-node state. */
      std::size_t
      memory_consumption() const;

      /** F_i = I + H_i of owned node @p i. */
      dealii::Tensor<2, 3>
      deformation_gradient(const unsigned int i) const
      {
        dealii::Tensor<2, 3> F = displacement_gradient[i];
        for (unsigned int d = 0; d < 3; ++d)
          F[d][d] += 1.;
        return F;
      }

      /** B_i of every local node (the ghosts' filled by the exchange),
       * times the blending weight alpha_i if there is one. */
      std::vector<dealii::Tensor<2, 3>> &
      get_force_operators()
      {
        return force_operator;
      }

      const NodeSet &
      get_nodes() const
      {
        return nodes;
      }
      BondFamilies &
      get_bonds()
      {
        return bonds;
      }
      const BondFamilies &
      get_bonds() const
      {
        return bonds;
      }
      double
      get_horizon() const
      {
        return horizon;
      }
      double
      get_density() const
      {
        return density;
      }

      // Kinematic fields, one entry per local node.
      std::vector<dealii::Tensor<1, 3>> displacement;
      std::vector<dealii::Tensor<1, 3>> velocity;
      std::vector<dealii::Point<3>>     current_position;
      /** Internal force density [N/m^3] of owned nodes. */
      std::vector<dealii::Tensor<1, 3>> force_density;

      // Per-node correspondence state (owned nodes).
      std::vector<dealii::Tensor<2, 3>> shape_tensor_inverse;
      /** H = F - I, kept apart from the identity: F = I + H would round
       * strains of 1e-13 to three digits. */
      std::vector<dealii::Tensor<2, 3>>          displacement_gradient;
      std::vector<dealii::Tensor<2, 3>>          deformation_gradient_rate;
      std::vector<dealii::Tensor<2, 3>>          rotation;
      std::vector<dealii::Tensor<2, 3>>          left_stretch;
      std::vector<Materials::MaterialState>      material_state;
      std::vector<dealii::SymmetricTensor<2, 3>> cauchy_stress;
      /** Stress work per unit reference volume [J/m^3]. */
      std::vector<double>       strain_energy_density;
      std::vector<std::uint8_t> detached;
      /**
       * Blending weight alpha of every local node (empty: 1 everywhere).
       * With it the energy is sum_i alpha_i V_i W_i and the force state of
       * node i is scaled by alpha_i (energy-based coupling).
       */
      std::vector<double> weight;
      /**
       * Per local node (empty: none): the node's force state has weight
       * alpha = 0 and its family holds only nodes without unknowns of
       * their own (a coupling's ghost layer), so nothing it computes
       * enters the motion. update_stresses() passes it over (its stress
       * stays that of the start) and compute_deformation_gradients() may.
       */
      std::vector<std::uint8_t> inert;


    private:
      /** compute_force_densities() without or with the weights, and
       * with the family sums of the control energy if @p family_sums. */
      template <bool blended, bool with_energy>
      void
      compute_force_densities_impl(double *family_sums);

      /** sum_j w |Y - F_i xi|^2 over the intact bonds of node @p i,
       * bond by bond. */
      double
      control_family_sum_of(const unsigned int i) const;

      /** The owned nodes whose family changed (bonds broke) since the
       * last compute_deformation_gradients(), each once, and their
       * flags. */
      std::vector<unsigned int> changed_families;
      std::vector<std::uint8_t> family_changed;

      /**
       * The stress of node i displaced from the stress-free reference to
       * F = R U (its polar decomposition): the rate form integrated along
       * the pure stretch U(s) = I + s (U - I), s from 0 to 1, whose rate
       * of deformation is D = (U - I) U(s)^-1 (symmetric: U(s) and U are
       * coaxial) and whose rotation stays I; the stress is then turned by
       * R. A rigid rotation is stress free, and for small strains the
       * stress is the linear law's C : eps of the finite elements. The
       * stress work along the path is the node's strain energy. Nodes
       * whose displacement and neighbours' displacements are zero keep
       * the zero stress (to the bit: F = I only up to round-off).
       */
      void
      initial_stress(const unsigned int i);

      /** B_i = P_i K_i^-1 - C_s (c/delta) H_i: with it the force of a
       * bond is mu w V_j [(B_i + B_j) xi + 2 C_s (c/delta) (u_j - u_i)],
       * the control term Y - F xi = (u_j - u_i) - H xi without the two
       * large terms xi that cancel. Blended, alpha_i B_i is stored. */
      void
      compute_force_operator(const unsigned int i);

      NodeSet      nodes;
      BondFamilies bonds;
      double       horizon;
      /** The parameter that set the horizon, for messages:
       * Peridynamics/Horizon if given, else Peridynamics/Horizon factor. */
      std::string horizon_parameter;
      double      density;
      double      micromodulus;
      /** lambda + 2 mu, the largest stiffness of the linear response. */
      double p_wave_modulus;
      /** node_time_step() of every owned node and their minimum. */
      std::vector<double> node_time_steps;
      double              min_node_time_step = 0;
      /** Recompute min_node_time_step. */
      void
      update_minimum_node_time_step();
      /** C_s c / delta. */
      double                                    stabilization_modulus;
      double                                    max_condition;
      std::pair<double, unsigned int>           worst_condition{0., 0};
      std::unique_ptr<Materials::MaterialModel> material;
      std::vector<dealii::Tensor<2, 3>>         force_operator;
    };
  } // namespace PD
} // namespace perideal

#endif
