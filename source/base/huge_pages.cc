#include <perideal/base/huge_pages.h>

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <new>

namespace perideal
{
  namespace Base
  {
    void
    advise_huge_pages(const void *data, const std::size_t bytes)
    {
      constexpr std::uintptr_t page = std::uintptr_t(2) << 20;
      if (data == nullptr || bytes < 4 * page)
        return;
      const auto           begin = reinterpret_cast<std::uintptr_t>(data);
      const std::uintptr_t first = (begin + page - 1) & ~(page - 1);
      const std::uintptr_t last  = (begin + bytes) & ~(page - 1);
      // Advice only: where the kernel has no transparent huge pages the
      // call fails and the array stays on small pages.
      if (last > first)
        madvise(reinterpret_cast<void *>(first), last - first, MADV_HUGEPAGE);
    }



    namespace
    {
      constexpr std::size_t huge_page = std::size_t(2) << 20;
      /** Below this an array stays on small pages: rounding it up to a
       * whole huge page would cost more memory than its faults cost time. */
      constexpr std::size_t huge_page_threshold = std::size_t(1) << 20;

      std::size_t
      rounded_to_huge_pages(const std::size_t bytes)
      {
        return (bytes + huge_page - 1) / huge_page * huge_page;
      }
    } // namespace



    void *
    allocate_on_huge_pages(const std::size_t bytes)
    {
      if (bytes < huge_page_threshold)
        return ::operator new(bytes);
      const std::size_t size = rounded_to_huge_pages(bytes);
      void *const       data = std::aligned_alloc(huge_page, size);
      if (data == nullptr)
        throw std::bad_alloc();
      // Advice only, as above.
      madvise(data, size, MADV_HUGEPAGE);
      return data;
    }



    void
    deallocate_on_huge_pages(void *const data, const std::size_t bytes) noexcept
    {
      if (bytes < huge_page_threshold)
        ::operator delete(data);
      else
        std::free(data);
    }
  } // namespace Base
} // namespace perideal
