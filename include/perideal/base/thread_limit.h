#ifndef perideal_base_thread_limit_h
#define perideal_base_thread_limit_h

#include <deal.II/base/multithread_info.h>

namespace perideal
{
  namespace Base
  {
    /**
     * Runs the enclosing scope on one thread (MultithreadInfo's limit set
     * to 1) and restores the limit at its end. For set-up work whose last
     * bits depend, inside deal.II, on the number of threads: FEValues gave
     * lumped masses (and the cell loop's gradients) one unit in the last
     * place apart on one and on two threads. Done on one thread, they are
     * the same for every thread count, and so is the run.
     */
    class ScopedSingleThread
    {
    public:
      ScopedSingleThread()
        : n_threads(dealii::MultithreadInfo::n_threads())
      {
        dealii::MultithreadInfo::set_thread_limit(1);
      }

      ~ScopedSingleThread()
      {
        dealii::MultithreadInfo::set_thread_limit(n_threads);
      }

      ScopedSingleThread(const ScopedSingleThread &) = delete;
      ScopedSingleThread &
      operator=(const ScopedSingleThread &) = delete;

    private:
      const unsigned int n_threads;
    };
  } // namespace Base
} // namespace perideal

#endif
