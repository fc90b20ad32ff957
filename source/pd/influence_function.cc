#include <perideal/base/input_error.h>
#include <perideal/pd/influence_function.h>

#include <cmath>

namespace perideal
{
  namespace PD
  {
    InfluenceFunction::InfluenceFunction(const std::string &name,
                                         const double       horizon)
      : horizon(horizon)
    {
      if (name == "constant")
        kind = Kind::constant;
      else if (name == "conical")
        kind = Kind::conical;
      else if (name == "inverse distance")
        kind = Kind::inverse_distance;
      else if (name == "gaussian")
        kind = Kind::gaussian;
      else
        throw InputError("Peridynamics/Influence function",
                         "unknown name '" + name + "'; allowed: " + names());
    }



    double
    InfluenceFunction::operator()(const double r) const
    {
      switch (kind)
        {
          case Kind::constant:
            return 1.;
          case Kind::conical:
            return 1. - r / horizon;
          case Kind::inverse_distance:
            return horizon / r;
          case Kind::gaussian:
            return std::exp(-4. * r * r / (horizon * horizon));
        }
      return 1.;
    }



    std::string
    InfluenceFunction::names()
    {
      return "constant|conical|inverse distance|gaussian";
    }
  } // namespace PD
} // namespace perideal
