#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/geometry/region.h>

#include <deal.II/base/utilities.h>

namespace perideal
{
  namespace Geometry
  {
    Region
    Region::parse(const std::string &text_in,
                  const double       tol,
                  const std::string &parameter_name)
    {
      Region            region;
      const std::string text = dealii::Utilities::trim(text_in);
      region.text            = text;
      region.tolerance       = tol;
      const std::string allowed =
        "allowed: 'all', 'box x0,y0,z0,x1,y1,z1' or 'plane px,py,pz,nx,ny,nz'";
      if (text == "all")
        return region;
      const auto space = text.find(' ');
      require(space != std::string::npos,
              parameter_name,
              "'" + text + "' is not a region; " + allowed);
      const std::string         kind = text.substr(0, space);
      const std::vector<double> v =
        Base::parse_doubles(text.substr(space + 1), parameter_name, 6);
      if (kind == "box")
        {
          region.kind = Kind::box;
          for (unsigned int d = 0; d < 3; ++d)
            {
              region.a[d] = std::min(v[d], v[d + 3]) - tol;
              region.b[d] = std::max(v[d], v[d + 3]) + tol;
            }
        }
      else if (kind == "plane")
        {
          region.kind = Kind::plane;
          region.a    = dealii::Point<3>(v[0], v[1], v[2]);
          for (unsigned int d = 0; d < 3; ++d)
            region.normal[d] = v[d + 3];
          require(region.normal.norm() > 0,
                  parameter_name,
                  "the plane normal must not be zero");
          region.normal /= region.normal.norm();
        }
      else
        throw InputError(parameter_name,
                         "unknown region kind '" + kind + "'; " + allowed);
      return region;
    }



    bool
    Region::contains(const dealii::Point<3> &p) const
    {
      switch (kind)
        {
          case Kind::all:
            return true;
          case Kind::box:
            for (unsigned int d = 0; d < 3; ++d)
              if (p[d] < a[d] || p[d] > b[d])
                return false;
            return true;
          case Kind::plane:
            return std::abs((p - a) * normal) <= tolerance;
        }
      return false;
    }
  } // namespace Geometry
} // namespace perideal
