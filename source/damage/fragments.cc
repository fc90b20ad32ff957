#include <perideal/damage/fragments.h>

#include <numeric>

namespace perideal
{
  namespace Damage
  {
    std::vector<unsigned int>
    fragment_labels(const PD::BondFamilies &bonds, const unsigned int n_owned)
    {
      // Union-find with path halving; the root is the smallest index.
      std::vector<unsigned int> parent(n_owned);
      std::iota(parent.begin(), parent.end(), 0u);
      auto find = [&](unsigned int a) {
        while (parent[a] != a)
          a = parent[a] = parent[parent[a]];
        return a;
      };
      for (unsigned int i = 0; i < n_owned; ++i)
        for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
          if (bonds.intact[b] && bonds.neighbor[b] < n_owned)
            {
              const unsigned int a = find(i), c = find(bonds.neighbor[b]);
              if (a != c)
                parent[std::max(a, c)] = std::min(a, c);
            }
      for (unsigned int i = 0; i < n_owned; ++i)
        parent[i] = find(i);
      return parent;
    }



    unsigned int
    count_fragments(const PD::BondFamilies &bonds,
                    const unsigned int      n_owned,
                    const unsigned int      minimum_size)
    {
      const std::vector<unsigned int> label = fragment_labels(bonds, n_owned);
      std::vector<unsigned int>       size(n_owned, 0);
      for (const unsigned int l : label)
        ++size[l];
      unsigned int n = 0;
      for (const unsigned int s : size)
        n += (s > minimum_size);
      return n;
    }
  } // namespace Damage
} // namespace perideal
