#include <perideal/damage/fragments.h>

#include <algorithm>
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



    namespace
    {
      /** Union-find over Morton positions with path halving. */
      struct DisjointSets
      {
        explicit DisjointSets(const unsigned int n)
          : parent(n)
        {
          std::iota(parent.begin(), parent.end(), 0u);
        }
        unsigned int
        find(unsigned int a)
        {
          while (parent[a] != a)
            a = parent[a] = parent[parent[a]];
          return a;
        }
        void
        join(const unsigned int a, const unsigned int b)
        {
          const unsigned int x = find(a), y = find(b);
          if (x != y)
            parent[std::max(x, y)] = std::min(x, y);
        }
        std::vector<unsigned int> parent;
      };
    } // namespace



    Fragments
    find_fragments(const PD::NodeSet      &nodes,
                   const PD::BondFamilies &bonds,
                   const unsigned int      minimum_size,
                   const MPI_Comm          comm)
    {
      const unsigned int n = nodes.n_global;
      DisjointSets       sets(n);
      for (unsigned int i = 0; i < nodes.n_owned; ++i)
        for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
          if (bonds.intact[b])
            sets.join(nodes.position(i), nodes.position(bonds.neighbor[b]));
      for (unsigned int p = 0; p < n; ++p)
        sets.parent[p] = sets.find(p);

      const unsigned int n_ranks =
        dealii::Utilities::MPI::n_mpi_processes(comm);
      const bool root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
      std::vector<unsigned int> all(root ? std::size_t(n) * n_ranks : 0);
      const int                 ierr = MPI_Gather(sets.parent.data(),
                                  n,
                                  MPI_UNSIGNED,
                                  all.data(),
                                  n,
                                  MPI_UNSIGNED,
                                  0,
                                  comm);
      AssertThrowMPI(ierr);
      Fragments result;
      if (!root)
        return result;
      DisjointSets merged(n);
      for (unsigned int r = 0; r < n_ranks; ++r)
        for (unsigned int p = 0; p < n; ++p)
          merged.join(p, all[std::size_t(r) * n + p]);
      // Roots are the smallest position of their component.
      std::vector<unsigned int> size(n, 0);
      for (unsigned int p = 0; p < n; ++p)
        ++size[merged.find(p)];
      std::vector<unsigned int> counted;
      for (unsigned int p = 0; p < n; ++p)
        if (size[p] > minimum_size)
          counted.push_back(p);
      std::stable_sort(counted.begin(),
                       counted.end(),
                       [&](const unsigned int a, const unsigned int b) {
                         return size[a] > size[b];
                       });
      std::vector<unsigned int> number(n, 0);
      for (unsigned int k = 0; k < counted.size(); ++k)
        number[counted[k]] = k + 1;
      result.n_fragments = counted.size();
      result.fragment_of_position.resize(n);
      for (unsigned int p = 0; p < n; ++p)
        result.fragment_of_position[p] = number[merged.find(p)];
      return result;
    }



    unsigned int
    count_fragments(const PD::NodeSet      &nodes,
                    const PD::BondFamilies &bonds,
                    const unsigned int      minimum_size,
                    const MPI_Comm          comm)
    {
      return find_fragments(nodes, bonds, minimum_size, comm).n_fragments;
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
