#ifndef perideal_fem_matrix_free_force_h
#define perideal_fem_matrix_free_force_h

#include <perideal/fem/internal_force.h>

#include <deal.II/base/point.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>

#include <memory>
#include <utility>

namespace perideal
{
  namespace FEM
  {
    /**
     * The internal force of InternalForce, f = -int w grad(phi_i) : P dV
     * condensed by the hanging-node constraints, evaluated matrix-free by
     * deal.II's MatrixFree and FEEvaluation: sum factorisation on the
     * reference cell instead of stored shape gradients, batches of cells
     * in VectorizedArray<double> lanes, and MatrixFree's task scheme over
     * the threads of MultithreadInfo. The same elastic laws, weight w,
     * damping, strain energy and von Mises check as InternalForce, and the
     * same results up to round-off (tests/fem_matrix_free.cc compares
     * them); InternalForce stays as the reference.
     *
     * The state vectors may have any ghost layout that holds the dofs of
     * the owned cells (the layout of FiniteElementRegion is that of the
     * locally relevant dofs); such vectors are copied into MatrixFree's own
     * layout (owned part and ghosts, no messages). Vectors made by
     * initialize_dof_vector() are used in place.
     *
     * The thread count is read when the object is built
     * (MultithreadInfo::set_thread_limit() before the constructor).
     */
    class MatrixFreeInternalForce : public ForceKernel
    {
    public:
      using Damping = DampingParameters;

      /** The arguments of InternalForce; @p mapping, @p dof_handler and
       * @p constraints must outlive the object. Polynomial degrees 1 to 4
       * have compiled kernels. */
      MatrixFreeInternalForce(
        const dealii::Mapping<3>                &mapping,
        const dealii::DoFHandler<3>             &dof_handler,
        const dealii::AffineConstraints<double> &constraints,
        const ElasticLaw                        &law,
        const Damping                           &damping = Damping(),
        const WeightFunction                    &weight  = WeightFunction());

      ~MatrixFreeInternalForce() override;

      /**
       * f = internal force at displacement @p u and velocity @p v (v is
       * only read if damping is active). Both must satisfy the hanging-node
       * constraints; with ghost values set they are read without messages.
       * @p f is overwritten with the assembled, compressed force (ghost
       * entries zero). With @p local_energy, the strain energy of this
       * process's cells is evaluated in the same pass (as strain_energy(),
       * before the sum over processes).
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
       * process's cells where the weight w is at least 1/2, and the centre
       * of its cell (not collective), as InternalForce::max_von_mises(). */
      std::pair<double, dealii::Point<3>>
      max_von_mises(const VectorType &u) const override;

      /** Give @p v MatrixFree's layout (owned dofs and the ghosts of the
       * owned cells); such vectors skip the copies of compute(). */
      void
      initialize_dof_vector(VectorType &v) const;

      /** Cells per batch (the VectorizedArray lanes the kernels use). */
      static unsigned int
      n_lanes();

    private:
      /** MatrixFree, the per-point weights and the kernels, kept out of
       * the header (MatrixFree's headers are heavy). */
      struct Data;
      std::unique_ptr<Data> data;
    };
  } // namespace FEM
} // namespace perideal

#endif
