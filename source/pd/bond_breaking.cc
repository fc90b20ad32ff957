#include <perideal/base/huge_pages.h>
#include <perideal/pd/bond_breaking.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parallel.h>

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace perideal
{
  namespace PD
  {
    Damage::BondView
    bond_view(CorrespondenceModel &model)
    {
      BondFamilies    &bonds = model.get_bonds();
      Damage::BondView view;
      view.n_owned            = model.get_nodes().n_owned;
      view.n_bonds            = bonds.n_bonds();
      view.offset             = bonds.offset.data();
      view.neighbor           = bonds.neighbor.data();
      view.intact             = bonds.intact.data();
      view.reference_position = model.get_nodes().reference_position.data();
      view.current_position   = model.current_position.data();
      view.detached           = model.detached.data();
      return view;
    }



    void
    initialize_critical_values(Damage::BondFailure &failure,
                               CorrespondenceModel &model,
                               const double         bulk_modulus)
    {
      failure.initialize(bond_view(model),
                         model.get_nodes().global_id,
                         model.get_horizon(),
                         bulk_modulus);
    }



    unsigned long
    BondBreaking::apply(Damage::BondFailure &failure,
                        CorrespondenceModel &model,
                        const GhostExchange *ghosts,
                        const bool           test_protected)
    {
      if (!failure.active())
        return n_broken;
      const NodeSet     &nodes   = model.get_nodes();
      BondFamilies      &bonds   = model.get_bonds();
      const unsigned int n_owned = nodes.n_owned;
      Base::resize_on_huge_pages(strain, nodes.n_local());
      dealii::parallel::apply_to_subranges(
        0u,
        n_owned,
        [&](const unsigned int begin, const unsigned int end) {
          for (unsigned int i = begin; i < end; ++i)
            strain[i] = model.lagrangian_strain(i);
        },
        256);
      if (ghosts)
        ghosts->update(strain);

      Damage::BondView view          = bond_view(model);
      const bool pass_over_protected = !test_protected && !is_protected.empty();
      if (pass_over_protected)
        view.passed_over = is_protected.data();
      if (!is_protected.empty())
        save_guarded_status(bonds);
      failure.find_broken_bonds(view, strain, lost_bond);
      const MPI_Comm comm = ghosts ? ghosts->get_communicator() : MPI_COMM_SELF;
      if (!is_protected.empty())
        keep_protected_bonds(model, comm, !pass_over_protected);
      std::vector<unsigned int> changed;
      for (unsigned int i = 0; i < n_owned; ++i)
        if (lost_bond[i])
          {
            changed.push_back(i);
            for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
              bonds.clear_weight_if_broken(b);
          }
      if (!dealii::Utilities::MPI::logical_or(!changed.empty(), comm))
        return n_broken;
      model.update_after_bond_breaking(changed);

      // A node detached on another process took its bonds with it there;
      // the bonds to it break here too, which may detach more nodes.
      if (ghosts && ghosts->n_processes() > 1)
        for (bool more = true; more;)
          {
            ghosts->update(model.detached);
            // Only a ghost newly detached has intact bonds to it: the pass
            // over every bond is for steps where one is.
            const unsigned int n_detached =
              std::count_if(model.detached.begin() + n_owned,
                            model.detached.begin() + nodes.n_local(),
                            [](const std::uint8_t d) { return d != 0; });
            const bool newly_detached = n_detached != n_detached_ghosts;
            n_detached_ghosts         = n_detached;
            std::vector<unsigned int> hit;
            for (unsigned int i = 0; newly_detached && i < n_owned; ++i)
              {
                bool lost = false;
                for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1];
                     ++b)
                  if (bonds.intact[b] && bonds.neighbor[b] >= n_owned &&
                      model.detached[bonds.neighbor[b]])
                    {
                      bonds.mark_broken(b);
                      lost = true;
                    }
                if (lost)
                  hit.push_back(i);
              }
            if (!hit.empty())
              model.update_after_bond_breaking(hit);
            more = dealii::Utilities::MPI::logical_or(!hit.empty(), comm);
          }

      recount(model, comm);
      return n_broken;
    }



    void
    BondBreaking::recount(const CorrespondenceModel &model, const MPI_Comm comm)
    {
      const BondFamilies &bonds = model.get_bonds();
      const std::uint8_t *mu    = bonds.intact.data();
      // The status bytes are 0 or 1: eight of them summed by one multiply
      // (the sum, at most 8, lands in the top byte), on the threads.
      const unsigned long n_intact =
        dealii::parallel::accumulate_from_subranges<unsigned long>(
          [mu](const std::size_t begin, const std::size_t end) {
            unsigned long count = 0;
            std::size_t   b     = begin;
            for (; b + 8 <= end; b += 8)
              {
                std::uint64_t word;
                std::memcpy(&word, mu + b, sizeof(word));
                count += (word * 0x0101010101010101ull) >> 56;
              }
            for (; b < end; ++b)
              count += mu[b];
            return count;
          },
          std::size_t(0),
          std::size_t(bonds.n_bonds()),
          1 << 16);
      const unsigned long n_broken_directed = bonds.n_bonds() - n_intact;
      n_broken = dealii::Utilities::MPI::sum(n_broken_directed, comm) / 2;
    }



    void
    BondBreaking::protect(std::vector<std::uint8_t> protected_node,
                          const BondFamilies       &bonds)
    {
      is_protected = std::move(protected_node);
      guarded.clear();
      const unsigned int n_owned = bonds.offset.size() - 1;
      for (unsigned int i = 0; i < n_owned; ++i)
        {
          bool has_protected = is_protected[i] != 0;
          for (unsigned int b = bonds.offset[i];
               !has_protected && b < bonds.offset[i + 1];
               ++b)
            has_protected = is_protected[bonds.neighbor[b]] != 0;
          if (has_protected)
            guarded.push_back(i);
        }
    }



    void
    BondBreaking::save_guarded_status(const BondFamilies &bonds)
    {
      guarded_status.clear();
      for (const unsigned int i : guarded)
        guarded_status.insert(guarded_status.end(),
                              bonds.intact.begin() + bonds.offset[i],
                              bonds.intact.begin() + bonds.offset[i + 1]);
    }



    void
    BondBreaking::keep_protected_bonds(CorrespondenceModel &model,
                                       const MPI_Comm       comm,
                                       const bool tested_from_both_ends)
    {
      BondFamilies &bonds   = model.get_bonds();
      const auto   &X       = model.get_nodes().reference_position;
      unsigned long n_local = 0;
      double        first[3];
      // Only the guarded nodes have protected bonds; any other node that
      // lost a bond keeps lost_bond.
      std::size_t next = 0;
      for (const unsigned int i : guarded)
        {
          const std::size_t first_status = next;
          next += bonds.offset[i + 1] - bonds.offset[i];
          if (!lost_bond[i])
            continue;
          // A bond marked in this call was intact before it.
          bool other_break = false;
          for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
            if (!bonds.intact[b] &&
                guarded_status[first_status + (b - bonds.offset[i])])
              {
                const unsigned int j = bonds.neighbor[b];
                if (is_protected[i] || is_protected[j])
                  {
                    bonds.intact[b] = 1;
                    // Where: the protected end (in the overlap or the
                    // ghost layer).
                    if (n_local++ == 0)
                      for (unsigned int d = 0; d < 3; ++d)
                        first[d] = is_protected[i] ? X[i][d] : X[j][d];
                  }
                else
                  other_break = true;
              }
          lost_bond[i] = other_break;
        }
      // Directed counts: each bond is tested from both ends, or only from
      // its unprotected one.
      const unsigned long n_directed =
        dealii::Utilities::MPI::sum(n_local, comm);
      n_critical_protected =
        tested_from_both_ends ? (n_directed + 1) / 2 : n_directed;
      if (n_directed == 0)
        return;
      // The position reported is that of the lowest rank with one.
      const unsigned int rank = dealii::Utilities::MPI::this_mpi_process(comm);
      const unsigned int from = dealii::Utilities::MPI::min(
        n_local > 0 ? rank : dealii::numbers::invalid_unsigned_int, comm);
      double position[3] = {0, 0, 0};
      if (rank == from)
        for (unsigned int d = 0; d < 3; ++d)
          position[d] = first[d];
      for (unsigned int d = 0; d < 3; ++d)
        critical_position[d] = dealii::Utilities::MPI::sum(position[d], comm);
    }
  } // namespace PD
} // namespace perideal
