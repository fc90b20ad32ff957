#ifndef perideal_geometry_probe_points_h
#define perideal_geometry_probe_points_h

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>

#include <vector>

namespace perideal
{
  namespace Geometry
  {
    /** Declare the subsection "Probes". */
    void
    declare_probe_parameters(dealii::ParameterHandler &prm);

    /** The probe points of the subsection "Probes". */
    std::vector<dealii::Point<3>>
    parse_probe_points(dealii::ParameterHandler &prm);
  } // namespace Geometry
} // namespace perideal

#endif
