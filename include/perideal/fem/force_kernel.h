#ifndef perideal_fem_force_kernel_h
#define perideal_fem_force_kernel_h

#include <deal.II/base/point.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <utility>

namespace perideal
{
  namespace FEM
  {
    using VectorType = dealii::LinearAlgebra::distributed::Vector<double>;

    /**
     * The internal force of the finite element mesh,
     * f = -int w grad(phi_i) : P dV, and what is read from the same
     * gradients: the interface that the cell loop (InternalForce) and the
     * matrix-free evaluation (MatrixFreeInternalForce) share, so that
     * FiniteElementRegion chooses between them once, where it builds one.
     */
    class ForceKernel
    {
    public:
      virtual ~ForceKernel() = default;

      /**
       * f = internal force at displacement @p u and velocity @p v (v is
       * only read if damping is active). With @p local_energy, also this
       * process's part of the strain energy at @p u, from the same
       * gradients (what strain_energy() sums, without a pass of its own).
       */
      virtual void
      compute(const VectorType &u,
              const VectorType &v,
              VectorType       &f,
              double           *local_energy = nullptr) const = 0;

      /** Strain energy int w W(grad u) dV over the whole body
       * (collective). */
      virtual double
      strain_energy(const VectorType &u) const = 0;

      /** The largest von Mises stress at the quadrature points of this
       * process's cells where the weight w is at least 1/2 (where the
       * finite elements carry most of the energy) at displacement @p u,
       * and the centre of its cell (not collective). */
      virtual std::pair<double, dealii::Point<3>>
      max_von_mises(const VectorType &u) const = 0;
    };
  } // namespace FEM
} // namespace perideal

#endif
