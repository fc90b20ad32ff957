// Base::reserve_on_huge_pages and assign_on_huge_pages: the elements and
// values are those of a plain reserve and assign, and where the kernel
// offers transparent huge pages on request ("[always]" or "[madvise]" in
// /sys/kernel/mm/transparent_hugepage/enabled) a touched 64 MiB array is
// backed by them (AnonHugePages in /proc/self/smaps_rollup grows by at
// least half of it).

#include <perideal/base/huge_pages.h>

#include "tests.h"

#include <fstream>
#include <numeric>
#include <sstream>
#include <string>

using namespace dealii;
using namespace perideal;

namespace
{
  bool
  huge_pages_offered()
  {
    std::ifstream in("/sys/kernel/mm/transparent_hugepage/enabled");
    std::string   line;
    std::getline(in, line);
    return line.find("[always]") != std::string::npos ||
           line.find("[madvise]") != std::string::npos;
  }

  /** AnonHugePages of this process [kB]. */
  long
  huge_kb()
  {
    std::ifstream in("/proc/self/smaps_rollup");
    std::string   key;
    long          value = 0;
    for (std::string line; std::getline(in, line);)
      {
        std::istringstream fields(line);
        if (fields >> key >> value && key == "AnonHugePages:")
          return value;
      }
    return 0;
  }
} // namespace

int
main()
{
  perideal_tests::initlog();
  const std::size_t n = std::size_t(8) << 20; // 64 MiB of doubles

  // Existing elements survive the move to the new storage.
  std::vector<double> v = {1.5, -2.5, 3.5};
  Base::reserve_on_huge_pages(v, n);
  deallog << "size " << v.size() << ", capacity >= n " << (v.capacity() >= n)
          << ", elements " << v[0] << " " << v[1] << " " << v[2] << std::endl;
  // Enough room already: nothing moves.
  const double *data = v.data();
  Base::reserve_on_huge_pages(v, 10);
  deallog << "kept its storage " << (v.data() == data) << std::endl;

  const long                 before = huge_kb();
  std::vector<std::uint32_t> w;
  Base::assign_on_huge_pages(w, 2 * n, 7u);
  std::iota(w.begin(), w.begin() + 1000, 0u);
  const long grown = huge_kb() - before;
  deallog << "assigned " << w.size() << " values, w[999] " << w[999]
          << ", w[2n-1] " << w.back() << std::endl;
  deallog << "huge pages where offered "
          << (!huge_pages_offered() || grown >= 32 * 1024) << std::endl;

  // Below the threshold the call is a plain reserve.
  std::vector<char> small;
  Base::reserve_on_huge_pages(small, 100);
  deallog << "small capacity >= 100 " << (small.capacity() >= 100) << std::endl;
}
