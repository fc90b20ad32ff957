#ifndef perideal_geometry_zone_h
#define perideal_geometry_zone_h

#include <deal.II/base/types.h>

#include <string>

namespace perideal
{
  namespace Geometry
  {
    /**
     * The model a cell of the scene belongs to, carried as the cell's
     * material id: peridynamic, the overlap where both models are blended,
     * or finite elements. A single-model scene has every cell in one zone.
     */
    enum class Zone : dealii::types::material_id
    {
      pd      = 0,
      overlap = 1,
      fe      = 2
    };

    /** "pd", "overlap" or "fe". */
    inline std::string
    zone_name(const Zone zone)
    {
      return zone == Zone::pd ? "pd" : zone == Zone::overlap ? "overlap" : "fe";
    }
  } // namespace Geometry
} // namespace perideal

#endif
