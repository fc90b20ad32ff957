#include <perideal/pd/fragments.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/thread_management.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <utility>
#include <vector>

namespace perideal
{
  namespace PD
  {
    namespace
    {
      /** Union-find with path halving; the root is the smallest index.
       * The parents live in @p storage (kept by the caller). */
      struct DisjointSets
      {
        DisjointSets(std::vector<unsigned int> &storage, const unsigned int n)
          : parent(storage)
        {
          parent.resize(n);
          std::iota(parent.begin(), parent.end(), 0u);
        }
        unsigned int
        find(unsigned int a)
        {
          while (parent[a] != a)
            a = parent[a] = parent[parent[a]];
          return a;
        }
        /** Join the set of @p b to the set whose root is @p root; the
         * root of the union. A node's bonds are joined through its root,
         * kept from bond to bond: one find per bond instead of two. */
        unsigned int
        join_to_root(const unsigned int root, const unsigned int b)
        {
          const unsigned int y = find(b);
          if (y == root)
            return root;
          parent[std::max(root, y)] = std::min(root, y);
          return std::min(root, y);
        }
        /** Join the sets of @p a and @p b. */
        void
        join(const unsigned int a, const unsigned int b)
        {
          join_to_root(find(a), b);
        }
        std::vector<unsigned int> &parent;
      };

      /** The first bond from @p b on (before @p end) whose status byte is
       * not 0, or @p end. */
      inline unsigned int
      next_intact(const std::uint8_t *intact,
                  unsigned int        b,
                  const unsigned int  end)
      {
        for (; b + 8 <= end; b += 8)
          {
            std::uint64_t word;
            std::memcpy(&word, intact + b, 8);
            if (word != 0)
              break;
          }
        while (b < end && intact[b] == 0)
          ++b;
        return b;
      }



      /**
       * The sets of @p sets (each node its own set on entry) joined across
       * every intact bond of the owned nodes, bonds with a @p permanent end
       * left out (if @p permanent is given); a bond between two owned nodes
       * once, from the smaller index. On the threads: each range of
       * owned nodes joins the bonds between its own nodes (their parents
       * stay inside the range, so the ranges touch disjoint entries), and
       * keeps the others (to another range or a ghost) for a join in turn
       * at the end. The sets are those of one pass in node order and each
       * root is still its set's smallest index, whatever the ranges.
       */
      void
      join_intact_bonds(DisjointSets       &sets,
                        const BondFamilies &bonds,
                        const unsigned int  n_owned,
                        const std::uint8_t *permanent)
      {
        using Bond                  = std::pair<unsigned int, unsigned int>;
        const unsigned int n_ranges = std::max(
          1u, std::min(dealii::MultithreadInfo::n_threads(), n_owned / 4096));
        std::vector<std::vector<Bond>> between(n_ranges);
        auto                           join_range = [&](const unsigned int r) {
          const unsigned int begin = std::uint64_t(n_owned) * r / n_ranges;
          const unsigned int end = std::uint64_t(n_owned) * (r + 1) / n_ranges;
          for (unsigned int i = begin; i < end; ++i)
            {
              if (permanent && permanent[i])
                continue;
              unsigned int       root = sets.find(i);
              const unsigned int last = bonds.offset[i + 1];
              for (unsigned int b = bonds.offset[i]; b < last; ++b)
                {
                  // Once bonds break, most status bytes are 0: eight at a
                  // time are skipped, and the neighbour is read only for
                  // an intact bond.
                  b = next_intact(bonds.intact.data(), b, last);
                  if (b == last)
                    break;
                  const unsigned int j = bonds.neighbor[b];
                  // An owned j < i joined this bond from its own family
                  // (the status of a bond between owned nodes is that of
                  // its reverse).
                  if (j < i || (permanent && permanent[j]))
                    continue;
                  if (j >= begin && j < end)
                    root = sets.join_to_root(root, j);
                  else
                    between[r].emplace_back(i, j);
                }
            }
        };
        dealii::Threads::TaskGroup<void> ranges;
        for (unsigned int r = 1; r < n_ranges; ++r)
          ranges +=
            dealii::Threads::new_task([&join_range, r]() { join_range(r); });
        join_range(0);
        ranges.join_all();
        for (const std::vector<Bond> &list : between)
          for (const auto &[i, j] : list)
            sets.join(i, j);
      }
    } // namespace



    std::vector<unsigned int>
    fragment_labels(const BondFamilies &bonds, const unsigned int n_owned)
    {
      std::vector<unsigned int> parent;
      DisjointSets              sets(parent, n_owned);
      for (unsigned int i = 0; i < n_owned; ++i)
        {
          unsigned int root = sets.find(i);
          for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
            if (bonds.intact[b] && bonds.neighbor[b] < n_owned)
              root = sets.join_to_root(root, bonds.neighbor[b]);
        }
      for (unsigned int i = 0; i < n_owned; ++i)
        parent[i] = sets.find(i);
      return parent;
    }



    PermanentComponents
    permanent_components(const NodeSet                   &nodes,
                         const BondFamilies              &bonds,
                         const std::vector<std::uint8_t> &permanent)
    {
      const unsigned int n_local = nodes.n_local(), n_owned = nodes.n_owned;
      std::vector<unsigned int> parent;
      DisjointSets              sets(parent, n_local);
      for (unsigned int i = 0; i < n_owned; ++i)
        {
          unsigned int root = sets.find(i);
          for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
            if (bonds.intact[b] &&
                (permanent[i] || permanent[bonds.neighbor[b]]))
              root = sets.join_to_root(root, bonds.neighbor[b]);
        }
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
                   const PermanentComponents *base,
                   FragmentWorkspace         *workspace)
    {
      const unsigned int n_local = nodes.n_local(), n_owned = nodes.n_owned;
      const MPI_Comm comm = ghosts ? ghosts->get_communicator() : MPI_COMM_SELF;
      const unsigned int n_ranks =
        dealii::Utilities::MPI::n_mpi_processes(comm);

      // Components of the local graph (owned nodes, their intact bonds,
      // ghosts as ends); they do not change below. A base adds those of
      // the permanent bonds.
      FragmentWorkspace  own;
      FragmentWorkspace &work = workspace ? *workspace : own;
      DisjointSets       sets(work.parent, n_local);
      join_intact_bonds(sets,
                        bonds,
                        n_owned,
                        base ? base->permanent->data() : nullptr);
      if (base)
        for (unsigned int l = 0; l < n_local; ++l)
          sets.join(l, base->root[l]);
      std::vector<unsigned int> &root = work.root;
      root.resize(n_local);
      for (unsigned int l = 0; l < n_local; ++l)
        root[l] = sets.find(l);

      // Labels fall to the smallest global id of the component: each pass
      // takes the minimum over the local components, the exchange carries
      // owned labels to their ghost copies. At a fixed point a label is
      // the same across every intact bond, hence on the whole component.
      std::vector<std::uint64_t> &label = work.label;
      label.assign(nodes.global_id.begin(), nodes.global_id.begin() + n_local);
      std::vector<std::uint64_t> &lowest = work.lowest;
      lowest.resize(n_local);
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

      // Sizes: owned nodes per label, counted through the roots (a root
      // carries its component's label; no search per node), summed on the
      // label's home process, which reports the components large enough
      // to count to rank 0.
      using LabelSize = std::pair<std::uint64_t, unsigned long>;
      std::vector<unsigned int> &count = work.count;
      count.assign(n_local, 0);
      for (unsigned int i = 0; i < n_owned; ++i)
        ++count[root[i]];
      // On one process every label is at home, and only the components
      // large enough to count are kept (at a fully broken lattice, one
      // per node would be).
      std::vector<LabelSize> counted;
      if (n_ranks == 1)
        {
          for (unsigned int l = 0; l < n_local; ++l)
            if (count[l] > minimum_size)
              counted.emplace_back(label[l], count[l]);
        }
      else
        {
          std::map<unsigned int, std::vector<LabelSize>> to_home;
          for (unsigned int l = 0; l < n_local; ++l)
            if (count[l] > 0)
              to_home[label[l] % n_ranks].emplace_back(label[l], count[l]);
          std::vector<LabelSize> home_size;
          for (const auto &[rank, list] :
               dealii::Utilities::MPI::some_to_some(comm, to_home))
            home_size.insert(home_size.end(), list.begin(), list.end());
          // The parts of a label from all processes, summed.
          std::sort(home_size.begin(), home_size.end());
          std::size_t n_labels = 0;
          for (std::size_t k = 0; k < home_size.size(); ++k)
            if (n_labels > 0 &&
                home_size[n_labels - 1].first == home_size[k].first)
              home_size[n_labels - 1].second += home_size[k].second;
            else
              home_size[n_labels++] = home_size[k];
          home_size.resize(n_labels);
          std::vector<LabelSize> large;
          for (const auto &[l, n] : home_size)
            if (n > minimum_size)
              large.emplace_back(l, n);
          for (const auto &list :
               dealii::Utilities::MPI::gather(comm, large, 0))
            counted.insert(counted.end(), list.begin(), list.end());
        }
      std::sort(counted.begin(),
                counted.end(),
                [](const auto &a, const auto &b) {
                  return a.second != b.second ? a.second > b.second :
                                                a.first < b.first;
                });
      if (n_ranks > 1)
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
