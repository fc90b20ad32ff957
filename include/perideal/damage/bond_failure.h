#ifndef perideal_damage_bond_failure_h
#define perideal_damage_bond_failure_h

#include <perideal/damage/critical_value_distribution.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/symmetric_tensor.h>

#include <cstdint>
#include <string>
#include <vector>

namespace perideal
{
  namespace Damage
  {
    /**
     * The bonds as the failure criteria see them, in compressed rows: the
     * bonds of owned node i are b in [offset[i], offset[i + 1]), bond b
     * joins i to local node neighbor[b] (owned or ghost). Positions cover
     * all local nodes. The view points into the peridynamic region's
     * arrays; only intact is written.
     */
    struct BondView
    {
      unsigned int            n_owned            = 0;
      unsigned int            n_bonds            = 0;
      const unsigned int     *offset             = nullptr;
      const unsigned int     *neighbor           = nullptr;
      std::uint8_t           *intact             = nullptr;
      const dealii::Point<3> *reference_position = nullptr;
      const dealii::Point<3> *current_position   = nullptr;
      /** Nodes whose bonds are all gone: nothing to test. */
      const std::uint8_t *detached = nullptr;
      /** If set, nodes whose bonds are not to be tested in this call. */
      const std::uint8_t *passed_over = nullptr;
    };

    /** Equivalent (distortional) strain sqrt(2/3 E':E'), E' = dev E
     * (Warren et al. 2009 eq. 28). */
    double
    equivalent_strain(const dealii::SymmetricTensor<2, 3> &E);

    /** Volumetric strain I1 + I2 + I3 of E (eq. 29), or I1 alone if
     * @p small_strain. */
    double
    volumetric_strain(const dealii::SymmetricTensor<2, 3> &E,
                      const bool                           small_strain);

    /**
     * Critical stretch of the bond-based model from the fracture energy:
     * s_c = sqrt(5 G_c / (9 K delta)) (Silling & Askari 2005, 3D).
     */
    double
    critical_stretch_from_fracture_energy(const double fracture_energy,
                                          const double bulk_modulus,
                                          const double horizon);

    /**
     * Bond strain with the bond's own stretch: the endpoint average
     * Ebar = (E_i + E_j)/2 with its normal component along the bond
     * direction n = xi/|xi| replaced by the bond's Green strain
     * s = (|Y|^2 - |xi|^2) / (2 |xi|^2):
     *   E_b = Ebar + (s - n.Ebar.n) n (x) n.
     * For an affine motion s = n.E.n, so E_b = Ebar. A bond that spans an
     * open crack between two nodes that have unloaded has a small Ebar but
     * a large s; E_b sees the crack.
     */
    dealii::SymmetricTensor<2, 3>
    bond_strain_with_stretch(const dealii::SymmetricTensor<2, 3> &E_average,
                             const dealii::Tensor<1, 3>          &xi,
                             const dealii::Tensor<1, 3>          &Y);

    /**
     * E_eq(E_b)^2 for E_b = bond_strain_with_stretch((E_i + E_j)/2, xi, Y),
     * in closed form without forming E_b: the per-bond evaluation in the
     * failure loop, where no bound lets bonds be passed over.
     */
    double
    equivalent_strain_squared_with_stretch(
      const dealii::SymmetricTensor<2, 3> &E_i,
      const dealii::SymmetricTensor<2, 3> &E_j,
      const dealii::Tensor<1, 3>          &xi,
      const dealii::Tensor<1, 3>          &Y);

    /**
     * Bond failure (subsection "Damage"): any combination of the
     * equivalent-strain, volumetric-strain and critical-stretch criteria,
     * each with its own per-bond critical values. The strain criteria use
     * the bond strain E_b = (E_i + E_j)/2 ("Bond strain = endpoint
     * average", the paper's) or bond_strain_with_stretch() ("endpoint
     * average with bond stretch"); both are symmetric in i and j, so both
     * directions of a bond decide alike and a bond breaks as a whole.
     * Breaking is irreversible.
     */
    class BondFailure
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** Whether any criterion is switched on. */
      bool
      active() const
      {
        return use_equivalent || use_volumetric || use_stretch;
      }

      /**
       * Draw the critical values of every bond of @p bonds, from the
       * global ids of its two nodes (so that they do not depend on the
       * partition or the local order); @p horizon and @p bulk_modulus give
       * the critical stretch of a fracture energy.
       */
      void
      initialize(const BondView                   &bonds,
                 const std::vector<std::uint64_t> &global_id,
                 const double                      horizon,
                 const double                      bulk_modulus);

      /**
       * Mark broken (intact = 0) every intact bond of an attached owned
       * node whose criterion value exceeds its critical value, with the
       * Lagrangian strain E of every local node (ghosts included) in
       * @p strain, and set lost_bond[i] = 1 for each owned node i that lost
       * one. Every test is symmetric in i and j to the bit, so both
       * directions of a bond decide alike and a bond breaks as a whole.
       * With the equivalent strain and the bond stretch alone, each pair
       * i->j, j->i of owned nodes is tested once, from the node of smaller
       * local index, and both are marked (the families are symmetric).
       */
      void
      find_broken_bonds(
        const BondView                                   &bonds,
        const std::vector<dealii::SymmetricTensor<2, 3>> &strain,
        std::vector<std::uint8_t>                        &lost_bond);

      /** Critical values of a criterion, per directed bond of the
       * @p n_bonds (tests; a constant one is stored only once). */
      std::vector<double>
      critical_values(const std::string &criterion,
                      const unsigned int n_bonds) const;

      /** Fragments must have more nodes than this to be counted. */
      unsigned int minimum_fragment_size = 10;

      /** Names a criterion list may contain. */
      static std::string
      criterion_names();

      /** The active criteria, e.g. "equivalent strain" (for messages). */
      std::string
      criteria_description() const;

    private:
      bool                      use_equivalent    = false;
      bool                      use_volumetric    = false;
      bool                      use_stretch       = false;
      bool                      small_strain      = false;
      bool                      with_bond_stretch = false;
      double                    fracture_energy   = 0;
      CriticalValueDistribution equivalent, volumetric, stretch;
      /** Per directed bond; empty for a constant distribution. */
      std::vector<double> equivalent_crit, volumetric_crit, stretch_crit;

      /** Per local node, the pass-over bound of the failure loop:
       * E_eq(E_i), plus 2/3 |E_i| with the bond stretch among other
       * criteria (a work array). */
      std::vector<double> node_bound;
    };
  } // namespace Damage
} // namespace perideal

#endif
