#include <perideal/base/parameter_tools.h>
#include <perideal/geometry/probe_points.h>

#include <deal.II/base/utilities.h>

namespace perideal
{
  namespace Geometry
  {
    void
    declare_probe_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Probes");
      prm.declare_entry("Points",
                        "",
                        dealii::Patterns::Anything(),
                        "Probe points 'x,y,z; x,y,z; ...' [m]. A peridynamic "
                        "probe reports the node nearest to the point (which "
                        "must lie within one spacing of a node); probes.csv "
                        "gives that node's reference position.");
      prm.leave_subsection();
    }



    std::vector<dealii::Point<3>>
    parse_probe_points(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Probes");
      std::vector<dealii::Point<3>> points;
      for (const std::string &p :
           dealii::Utilities::split_string_list(prm.get("Points"), ';'))
        if (!p.empty())
          points.push_back(Base::parse_point(p, "Probes/Points"));
      prm.leave_subsection();
      return points;
    }
  } // namespace Geometry
} // namespace perideal
