#ifndef perideal_pd_bond_breaking_h
#define perideal_pd_bond_breaking_h

#include <perideal/damage/bond_failure.h>
#include <perideal/pd/correspondence_model.h>
#include <perideal/pd/ghost_exchange.h>

#include <cstdint>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /** The bonds of @p model as the damage criteria see them. */
    Damage::BondView
    bond_view(CorrespondenceModel &model);

    /** Draw the critical values of every bond of @p model. */
    void
    initialize_critical_values(Damage::BondFailure &failure,
                               CorrespondenceModel &model,
                               const double         bulk_modulus);

    /**
     * The damage criteria applied to a correspondence body: the strains of
     * the owned nodes (exchanged to the ghosts), the bonds that
     * Damage::BondFailure finds broken lose their weight, K is recomputed
     * and nodes detached where bonds broke, and a detachment on another
     * process breaks the bonds to it here too. Holds the work arrays and
     * the count of broken bonds.
     */
    class BondBreaking
    {
    public:
      /**
       * Break the bonds of @p model that @p failure finds. With @p ghosts
       * the call is collective. Returns the number of broken bonds
       * (undirected) of the whole body so far. Without @p test_protected
       * the protected nodes' own families are passed over (none of their
       * bonds can break): the bonds from unprotected nodes to them are
       * still tested, and n_critical_protected_bonds() counts only those.
       */
      unsigned long
      apply(Damage::BondFailure &failure,
            CorrespondenceModel &model,
            const GhostExchange *ghosts         = nullptr,
            const bool           test_protected = true);

      /** Count the broken bonds of @p model again (after a restart
       * replaced the bonds' states; collective). */
      void
      recount(const CorrespondenceModel &model, const MPI_Comm comm);

      /** Broken bonds (undirected) of the whole body so far. */
      unsigned long
      n_broken_bonds() const
      {
        return n_broken;
      }

      /**
       * Bonds with an end where @p protected_node (per local node) is
       * non-zero never break (the overlap and ghost layer of a coupling):
       * a criterion reached on one is counted instead. @p bonds: the
       * families of the body, to find the owned nodes with such a bond.
       */
      void
      protect(std::vector<std::uint8_t> protected_node,
              const BondFamilies       &bonds);

      /** Protected bonds (undirected) at their criterion in the latest
       * apply(), over all processes (in one that did not test the
       * protected nodes' families: those with an unprotected end). */
      unsigned long
      n_critical_protected_bonds() const
      {
        return n_critical_protected;
      }

      /** Reference position of the protected end of one protected bond at
       * its criterion in the latest apply() (valid on every process if
       * there was one). */
      const dealii::Point<3> &
      critical_protected_bond_position() const
      {
        return critical_position;
      }

    private:
      /** Restore the protected bonds that find_broken_bonds() marked,
       * count them and clear lost_bond where nothing else broke. */
      void
      keep_protected_bonds(CorrespondenceModel &model,
                           const MPI_Comm       comm,
                           const bool           tested_from_both_ends);

      /** Keep the status of every bond of the guarded nodes, so that
       * keep_protected_bonds() tells the bonds marked in this call from
       * those broken before (by a detachment). */
      void
      save_guarded_status(const BondFamilies &bonds);

      std::vector<std::uint8_t> is_protected;
      /** The owned nodes with a bond that has a protected end (ascending),
       * found by protect(), and the status of their bonds, family after
       * family, before the latest check. */
      std::vector<unsigned int>                  guarded;
      std::vector<std::uint8_t>                  guarded_status;
      unsigned long                              n_critical_protected = 0;
      dealii::Point<3>                           critical_position;
      std::vector<dealii::SymmetricTensor<2, 3>> strain;
      std::vector<std::uint8_t>                  lost_bond;
      unsigned long                              n_broken = 0;
      /** Ghosts seen detached so far: a node never reattaches, and the
       * bonds to a detached ghost are broken when it is first seen. */
      unsigned int n_detached_ghosts = 0;
    };
  } // namespace PD
} // namespace perideal

#endif
