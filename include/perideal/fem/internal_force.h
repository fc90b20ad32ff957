#ifndef perideal_fem_internal_force_h
#define perideal_fem_internal_force_h

#include <perideal/fem/element_stiffness.h>
#include <perideal/fem/fe_parameters.h>
#include <perideal/fem/force_kernel.h>

#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <cstdint>
#include <functional>
#include <unordered_map>
#include <utility>
#include <vector>

namespace perideal
{
  namespace FEM
  {
    /**
     * The elastic law of the finite element side, written in terms of the
     * displacement gradient H = grad_X u (F = I + H): small-strain linear
     * elasticity or the total-Lagrangian St. Venant-Kirchhoff law. Both
     * give the first Piola-Kirchhoff stress P that the weak form
     * integrates, so one cell loop serves both.
     */
    class ElasticLaw
    {
    public:
      ElasticLaw(const FEParameters::Law law,
                 const double            lambda,
                 const double            mu);

      /** First Piola-Kirchhoff stress (equal to sigma for linear). */
      dealii::Tensor<2, 3>
      first_piola(const dealii::Tensor<2, 3> &H) const;

      /** Strain energy per reference volume [J/m^3]. */
      double
      energy_density(const dealii::Tensor<2, 3> &H) const;

      /** Cauchy stress sigma = J^-1 F S F^T (linear: the small-strain
       * stress). */
      dealii::SymmetricTensor<2, 3>
      cauchy_stress(const dealii::Tensor<2, 3> &H) const;

      /** C : sym(A): the isotropic elasticity tensor applied to A. */
      dealii::SymmetricTensor<2, 3>
      elastic_stress(const dealii::SymmetricTensor<2, 3> &strain) const
      {
        return lambda * dealii::trace(strain) *
                 dealii::unit_symmetric_tensor<3>() +
               2. * mu * strain;
      }

      /** The law and its Lame constants [Pa] (for other kernels of the
       * same law). */
      FEParameters::Law
      get_law() const
      {
        return law;
      }
      double
      get_lambda() const
      {
        return lambda;
      }
      double
      get_mu() const
      {
        return mu;
      }

    private:
      FEParameters::Law law;
      double            lambda, mu;
    };



    /** Optional viscous damping of the internal force (all off by
     * default). */
    struct DampingParameters
    {
      double stiffness  = 0; ///< stiffness-proportional beta [s]
      double linear     = 0; ///< bulk viscosity b1
      double quadratic  = 0; ///< bulk viscosity b2
      double density    = 0; ///< [kg/m^3]
      double wave_speed = 0; ///< dilatational [m/s]
      bool
      active() const
      {
        return stiffness > 0 || linear > 0 || quadratic > 0;
      }
    };



    /** A weight of the finite element energy at a reference point (1 -
     * alpha of a coupling); empty means 1 everywhere. */
    using WeightFunction = std::function<double(const dealii::Point<3> &)>;

    /**
     * The internal force vector f = -int w grad(phi_i) : P dV by a loop
     * over the locally owned cells (no global matrix, no solve), condensed
     * onto the unconstrained degrees of freedom by the hanging-node
     * constraints; w is the weight of a coupling (1 without one). Optional
     * damping adds a viscous stress from the velocity gradient.
     *
     * The shape gradients, quadrature weights and local dof indices of the
     * owned cells are computed once (the mesh does not move in the
     * reference frame), so a step is a threaded loop of small dense
     * algebra per cell followed by one scatter.
     *
     * Cells that are translates of each other share one gradient table,
     * and FE_Q(1)^3 and FE_Q(2)^3 without damping get a kernel with fixed
     * loop bounds; with the linear law, cells that also share their
     * weighted JxW share an element stiffness matrix (ElementStiffness)
     * and their force is f = -K u. FiniteElementRegion uses this class or
     * MatrixFreeInternalForce as FEParameters::matrix_free says (Finite
     * elements/Internal force kernel); the tests compare the two.
     */
    class InternalForce : public ForceKernel
    {
    public:
      using Damping = DampingParameters;

      InternalForce(const dealii::Mapping<3>                &mapping,
                    const dealii::DoFHandler<3>             &dof_handler,
                    const dealii::AffineConstraints<double> &constraints,
                    const ElasticLaw                        &law,
                    const Damping        &damping = Damping(),
                    const WeightFunction &weight  = WeightFunction());

      /**
       * f = internal force at displacement @p u and velocity @p v (both
       * with ghost values; v is only read if damping is active). @p f must
       * have the ghost layout of u; it is zeroed, assembled and compressed.
       * With @p local_energy, also this process's part of the strain
       * energy at @p u, from the same gradients (what strain_energy()
       * sums, without a pass of its own).
       */
      void
      compute(const VectorType &u,
              const VectorType &v,
              VectorType       &f,
              double           *local_energy = nullptr) const override;

      /** Strain energy int w W(grad u) dV over the whole body
       * (collective). */
      double
      strain_energy(const VectorType &u) const override;

      /** The largest von Mises stress at the quadrature points of this
       * process's cells where the weight w is at least 1/2 (where the finite
       * elements carry most of the energy) at displacement @p u, and the
       * centre of its cell (not collective). */
      std::pair<double, dealii::Point<3>>
      max_von_mises(const VectorType &u) const override;

      /** Number of element stiffness matrices shared by this process's
       * cells (0 unless the law is linear without damping, Q1 or Q2). */
      unsigned int
      n_stiffness_matrices() const
      {
        return stiffness_kernel ? stiffness.n_matrices() : 0;
      }

    private:
      /** The cell forces (and energies) of compute() into cell_force, any
       * element and law, with damping. */
      void
      compute_cell_forces(const VectorType &u,
                          const VectorType &v,
                          bool              with_energy) const;

      /** The same without damping for FE_Q(p)^3 with n_base_fixed base
       * functions and n_q_fixed points (Q1, Q2): fixed loop bounds. */
      template <unsigned int n_base_fixed, unsigned int n_q_fixed>
      void
      compute_undamped_cell_forces(const VectorType &u, bool with_energy) const;

      /** The force of cell @p c (displacements @p cu) into @p cf by the
       * kernel of compute_undamped_cell_forces(); returns its strain
       * energy if @p with_energy. */
      template <unsigned int n_base_fixed, unsigned int n_q_fixed>
      double
      undamped_cell_force(const unsigned int c,
                          const double      *cu,
                          double            *cf,
                          const bool         with_energy) const;

      /** compute() for the linear law without damping (Q1, Q2): f = -K u
       * for the cells with a shared matrix, the fixed-size kernel for the
       * others, scattered in two fixed halves. */
      template <unsigned int n_base_fixed, unsigned int n_q_fixed>
      void
      compute_by_stiffness(const VectorType &u,
                           VectorType       &f,
                           double           *local_energy) const;

      /** Index of @p table in #gradient, appended if no cell has it yet;
       * @p lookup maps a table's hash to the indices with it (set-up). */
      unsigned int
      find_or_add_gradient_set(
        const std::vector<double>                          &table,
        std::unordered_multimap<std::size_t, unsigned int> &lookup);

      /** grad N_a at the points of cell c: [(q * n_base + a) * 3 + d]. */
      const double *
      cell_gradients(unsigned int c) const;

      const dealii::Mapping<3>                &mapping;
      const dealii::DoFHandler<3>             &dof_handler;
      const dealii::AffineConstraints<double> &constraints;
      ElasticLaw                               law;
      Damping                                  damping;
      /** @name Per owned cell c (in iteration order), computed once */
      /** @{ */
      unsigned int n_cells = 0, n_dofs = 0, n_base = 0, n_q = 0;
      /** Vector component and scalar base function of cell dof i. */
      std::vector<unsigned int> component, base;
      /** Local (vector) and global index of cell dof i: [c * n_dofs + i]. */
      std::vector<unsigned int>                    local_dof;
      std::vector<dealii::types::global_dof_index> global_dof;
      /** 1 if a dof of the cell is constrained (hanging node). */
      std::vector<std::uint8_t> constrained;
      /** Distinct gradient tables, grad N_a at point q of table t:
       * [((t * n_q + q) * n_base + a) * 3 + d], and the table of each cell
       * (translated cells share one). */
      std::vector<double>       gradient;
      std::vector<unsigned int> gradient_set;
      /** Dof i moves component i % 3 with base function i / 3. */
      bool standard_layout = false;
      /** JxW times the weight w, and w: [c * n_q + q]. */
      std::vector<double> weighted_jxw, point_weight;
      /** Smallest vertex distance / degree (bulk viscosity length). */
      std::vector<double> length;
      /** Cell centres (for messages). */
      std::vector<dealii::Point<3>> centre;
      /** Shared stiffness matrices (linear law without damping). */
      bool             stiffness_kernel = false;
      ElementStiffness stiffness;
      /** The second half's forces in compute_by_stiffness(). */
      mutable VectorType f_second;
      /** Cell forces of a step [c * n_dofs + i] (work array). */
      mutable std::vector<double> cell_force;
      /** A value per cell (work array): the strain energy in compute(),
       * the largest von Mises stress in max_von_mises(). */
      mutable std::vector<double> cell_values;
      /** @} */
    };
  } // namespace FEM
} // namespace perideal

#endif
