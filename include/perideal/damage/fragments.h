#ifndef perideal_damage_fragments_h
#define perideal_damage_fragments_h

#include <perideal/pd/bond_families.h>

#include <vector>

namespace perideal
{
  namespace Damage
  {
    /**
     * Connected components of the graph of owned nodes joined by intact
     * bonds. Returns a component label per node (labels are the smallest
     * local index in the component).
     */
    std::vector<unsigned int>
    fragment_labels(const PD::BondFamilies &bonds, const unsigned int n_owned);

    /** Number of components with more than @p minimum_size nodes. */
    unsigned int
    count_fragments(const PD::BondFamilies &bonds,
                    const unsigned int      n_owned,
                    const unsigned int      minimum_size);
  } // namespace Damage
} // namespace perideal

#endif
