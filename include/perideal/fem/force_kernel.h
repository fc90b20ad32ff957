#ifndef perideal_fem_force_kernel_h
#define perideal_fem_force_kernel_h

#include <deal.II/base/multithread_info.h>
#include <deal.II/base/point.h>
#include <deal.II/base/thread_management.h>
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

    /**
     * A force loop in two fixed halves: @p first (zeroed before) into
     * @p dst and @p second into @p second_dst, side by side on two threads
     * or one after the other on one, then dst += second_dst over the owned
     * and ghost entries and the ghosts' sums sent to their owners. The
     * sums are the same on any number of threads.
     */
    template <typename First, typename Second>
    void
    run_in_two_halves(VectorType   &dst,
                      VectorType   &second_dst,
                      const First  &first,
                      const Second &second)
    {
      dst        = 0.;
      second_dst = 0.;
      if (dealii::MultithreadInfo::n_threads() > 1)
        {
          dealii::Threads::Task<void> task =
            dealii::Threads::new_task([&]() { second(second_dst); });
          first(dst);
          task.join();
        }
      else
        {
          first(dst);
          second(second_dst);
        }
      const unsigned int n_entries =
        dst.locally_owned_size() + dst.get_partitioner()->n_ghost_indices();
      for (unsigned int k = 0; k < n_entries; ++k)
        dst.local_element(k) += second_dst.local_element(k);
      dst.compress(dealii::VectorOperation::add);
    }
  } // namespace FEM
} // namespace perideal

#endif
