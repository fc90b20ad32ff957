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
       * (undirected) of the whole body so far.
       */
      unsigned long
      apply(Damage::BondFailure &failure,
            CorrespondenceModel &model,
            const GhostExchange *ghosts = nullptr);

      /** Broken bonds (undirected) of the whole body so far. */
      unsigned long
      n_broken_bonds() const
      {
        return n_broken;
      }

    private:
      std::vector<dealii::SymmetricTensor<2, 3>> strain;
      std::vector<std::uint8_t>                  lost_bond;
      unsigned long                              n_broken = 0;
    };
  } // namespace PD
} // namespace perideal

#endif
