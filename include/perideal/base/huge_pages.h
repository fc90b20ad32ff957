#ifndef perideal_base_huge_pages_h
#define perideal_base_huge_pages_h

#include <cstddef>
#include <vector>

namespace perideal
{
  namespace Base
  {
    /**
     * Ask the kernel to back the whole 2 MiB pages inside [@p data,
     * @p data + @p bytes) with transparent huge pages (madvise
     * MADV_HUGEPAGE; a no-op below 8 MiB, and where the kernel does not
     * offer them). The first touch of a large array costs one page fault
     * per 4 KiB page otherwise: on a virtual machine that was 2.3 s per
     * GiB, about a third of the set-up of a million peridynamic nodes.
     * The contents and the results are unchanged.
     */
    void
    advise_huge_pages(const void *data, std::size_t bytes);

    /**
     * Give @p v room for @p n elements on huge pages before anything is
     * written to it: call this before the resize, assign or push_back
     * that fills the array. Existing elements are kept.
     */
    template <typename T, typename Allocator>
    void
    reserve_on_huge_pages(std::vector<T, Allocator> &v, const std::size_t n)
    {
      if (n <= v.capacity())
        return;
      std::vector<T, Allocator> fresh;
      fresh.reserve(n);
      advise_huge_pages(fresh.data(), n * sizeof(T));
      fresh.insert(fresh.end(), v.begin(), v.end());
      v.swap(fresh);
    }

    /**
     * Room for @p bytes: from 1 MiB on, whole 2 MiB pages (aligned,
     * rounded up) with the advice of advise_huge_pages(); below, the
     * ordinary operator new. Throws std::bad_alloc.
     */
    void *
    allocate_on_huge_pages(std::size_t bytes);

    /** Give back what allocate_on_huge_pages(@p bytes) returned. */
    void
    deallocate_on_huge_pages(void *data, std::size_t bytes) noexcept;

    /**
     * The allocator of arrays that are written in full soon after they
     * are allocated, such as the buffers of a field frame: their first
     * touch costs one page fault per 2 MiB instead of one per 4 KiB.
     */
    template <typename T>
    struct HugePageAllocator
    {
      using value_type = T;

      HugePageAllocator() noexcept = default;
      template <typename U>
      HugePageAllocator(const HugePageAllocator<U> &) noexcept
      {}

      T *
      allocate(const std::size_t n)
      {
        return static_cast<T *>(allocate_on_huge_pages(n * sizeof(T)));
      }

      void
      deallocate(T *data, const std::size_t n) noexcept
      {
        deallocate_on_huge_pages(data, n * sizeof(T));
      }

      template <typename U>
      bool
      operator==(const HugePageAllocator<U> &) const noexcept
      {
        return true;
      }
      template <typename U>
      bool
      operator!=(const HugePageAllocator<U> &) const noexcept
      {
        return false;
      }
    };

    /** A std::vector through HugePageAllocator. */
    template <typename T>
    using HugePageVector = std::vector<T, HugePageAllocator<T>>;

    /** reserve_on_huge_pages(), then v.resize(n). */
    template <typename T, typename Allocator>
    void
    resize_on_huge_pages(std::vector<T, Allocator> &v, const std::size_t n)
    {
      reserve_on_huge_pages(v, n);
      v.resize(n);
    }

    /** reserve_on_huge_pages(), then v.assign(n, value). */
    template <typename T, typename Allocator>
    void
    assign_on_huge_pages(
      std::vector<T, Allocator>                            &v,
      const std::size_t                                     n,
      const typename std::vector<T, Allocator>::value_type &value)
    {
      v.clear();
      reserve_on_huge_pages(v, n);
      v.assign(n, value);
    }
  } // namespace Base
} // namespace perideal

#endif
