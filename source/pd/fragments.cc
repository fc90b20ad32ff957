#include <perideal/pd/fragments.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>

namespace perideal
{
  namespace PD
  {
    namespace
    {
      /** Union-find with path halving; the root is the smallest index. */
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



    std::vector<unsigned int>
    fragment_labels(const BondFamilies &bonds, const unsigned int n_owned)
    {
      DisjointSets sets(n_owned);
      for (unsigned int i = 0; i < n_owned; ++i)
        for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
          if (bonds.intact[b] && bonds.neighbor[b] < n_owned)
            sets.join(i, bonds.neighbor[b]);
      for (unsigned int i = 0; i < n_owned; ++i)
        sets.parent[i] = sets.find(i);
      return sets.parent;
    }



    PermanentComponents
    permanent_components(const NodeSet                   &nodes,
                         const BondFamilies              &bonds,
                         const std::vector<std::uint8_t> &permanent)
    {
      const unsigned int n_local = nodes.n_local(), n_owned = nodes.n_owned;
      DisjointSets       sets(n_local);
      for (unsigned int i = 0; i < n_owned; ++i)
        for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
          if (bonds.intact[b] && (permanent[i] || permanent[bonds.neighbor[b]]))
            sets.join(i, bonds.neighbor[b]);
      PermanentComponents base;
      base.permanent = &permanent;
      base.root.resize(n_local);
      for (unsigned int l = 0; l < n_local; ++l)
        base.root[l] = sets.find(l);
      return base;
    }



    Fragments
    find_fragments(const NodeSet             &nodes,
                   const BondFamilies        &bonds,
                   const unsigned int         minimum_size,
                   const GhostExchange       *ghosts,
                   const PermanentComponents *base)
    {
      const unsigned int n_local = nodes.n_local(), n_owned = nodes.n_owned;
      const MPI_Comm comm = ghosts ? ghosts->get_communicator() : MPI_COMM_SELF;
      const unsigned int n_ranks =
        dealii::Utilities::MPI::n_mpi_processes(comm);

      // Components of the local graph (owned nodes, their intact bonds,
      // ghosts as ends); they do not change below. A base holds those of
      // the permanent bonds already (each root its own parent).
      DisjointSets sets(n_local);
      if (base)
        sets.parent = base->root;
      const std::uint8_t *permanent = base ? base->permanent->data() : nullptr;
      for (unsigned int i = 0; i < n_owned; ++i)
        {
          if (permanent && permanent[i])
            continue;
          for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
            if (bonds.intact[b] && !(permanent && permanent[bonds.neighbor[b]]))
              sets.join(i, bonds.neighbor[b]);
        }
      std::vector<unsigned int> root(n_local);
      for (unsigned int l = 0; l < n_local; ++l)
        root[l] = sets.find(l);

      // Labels fall to the smallest global id of the component: each pass
      // takes the minimum over the local components, the exchange carries
      // owned labels to their ghost copies. At a fixed point a label is
      // the same across every intact bond, hence on the whole component.
      std::vector<std::uint64_t> label(nodes.global_id.begin(),
                                       nodes.global_id.begin() + n_local);
      std::vector<std::uint64_t> lowest(n_local);
      for (;;)
        {
          std::fill(lowest.begin(),
                    lowest.end(),
                    std::numeric_limits<std::uint64_t>::max());
          for (unsigned int l = 0; l < n_local; ++l)
            lowest[root[l]] = std::min(lowest[root[l]], label[l]);
          bool changed = false;
          for (unsigned int l = 0; l < n_local; ++l)
            {
              changed |= (l < n_owned && lowest[root[l]] < label[l]);
              label[l] = lowest[root[l]];
            }
          if (n_ranks == 1 ||
              !dealii::Utilities::MPI::logical_or(changed, comm))
            break;
          ghosts->update(label);
        }

      // Sizes: owned nodes per label, summed on the label's home process,
      // which reports the components large enough to count to rank 0.
      std::map<std::uint64_t, unsigned long> local_size;
      for (unsigned int i = 0; i < n_owned; ++i)
        ++local_size[label[i]];
      std::map<unsigned int,
               std::vector<std::pair<std::uint64_t, unsigned long>>>
        to_home;
      for (const auto &[l, n] : local_size)
        to_home[l % n_ranks].emplace_back(l, n);
      std::map<std::uint64_t, unsigned long> home_size;
      for (const auto &[rank, list] :
           dealii::Utilities::MPI::some_to_some(comm, to_home))
        for (const auto &[l, n] : list)
          home_size[l] += n;
      std::vector<std::pair<std::uint64_t, unsigned long>> large;
      for (const auto &[l, n] : home_size)
        if (n > minimum_size)
          large.emplace_back(l, n);
      std::vector<std::pair<std::uint64_t, unsigned long>> counted;
      for (const auto &list : dealii::Utilities::MPI::gather(comm, large, 0))
        counted.insert(counted.end(), list.begin(), list.end());
      std::sort(counted.begin(),
                counted.end(),
                [](const auto &a, const auto &b) {
                  return a.second != b.second ? a.second > b.second :
                                                a.first < b.first;
                });
      counted = dealii::Utilities::MPI::broadcast(comm, counted, 0);

      Fragments result;
      result.n_fragments = counted.size();
      std::map<std::uint64_t, unsigned int> number;
      for (unsigned int k = 0; k < counted.size(); ++k)
        number[counted[k].first] = k + 1;
      result.fragment_of_node.assign(n_owned, 0);
      for (unsigned int i = 0; i < n_owned; ++i)
        if (const auto it = number.find(label[i]); it != number.end())
          result.fragment_of_node[i] = it->second;
      return result;
    }



    unsigned int
    count_fragments(const BondFamilies &bonds,
                    const unsigned int  n_owned,
                    const unsigned int  minimum_size)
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
  } // namespace PD
} // namespace perideal
