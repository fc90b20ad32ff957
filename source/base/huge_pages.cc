#include <perideal/base/huge_pages.h>

#include <sys/mman.h>

#include <cstdint>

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
  } // namespace Base
} // namespace perideal
