#include <perideal/base/input_error.h>
#include <perideal/coupling/blending.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace perideal
{
  namespace Coupling
  {
    Profile
    parse_profile(const std::string &name, const std::string &parameter)
    {
      if (name == "linear")
        return Profile::linear;
      if (name == "cubic")
        return Profile::cubic;
      if (name == "quintic")
        return Profile::quintic;
      throw InputError(parameter,
                       "unknown profile '" + name +
                         "'; allowed: linear, cubic, quintic");
    }



    double
    profile_derivative(const Profile      profile,
                       const double       s,
                       const unsigned int order)
    {
      switch (profile)
        {
          case Profile::linear:
            return order == 0 ? s : order == 1 ? 1. : 0.;
          case Profile::cubic:
            switch (order)
              {
                case 0:
                  return s * s * (3. - 2. * s);
                case 1:
                  return 6. * s * (1. - s);
                case 2:
                  return 6. - 12. * s;
                default:
                  return order == 3 ? -12. : 0.;
              }
          case Profile::quintic:
            switch (order)
              {
                case 0:
                  return s * s * s * (10. + s * (-15. + 6. * s));
                case 1:
                  return 30. * s * s * (1. - s) * (1. - s);
                case 2:
                  return 60. * s * (1. - s) * (1. - 2. * s);
                default:
                  return order == 3 ? 60. * (1. - 6. * s + 6. * s * s) : 0.;
              }
        }
      return 0;
    }



    double
    max_third_derivative(const Profile profile)
    {
      // p''' is constant (cubic) or a parabola with its extremes at the
      // ends and the middle (quintic: 60, -30, 60).
      return profile == Profile::linear ? 0. :
             profile == Profile::cubic  ? 12. :
                                          60.;
    }



    BlendingWeight::BlendingWeight(
      const std::vector<dealii::BoundingBox<3>> &pd_zone,
      const double                               width,
      const Profile                              profile)
      : pd_zone(pd_zone)
      , width(width)
      , profile(profile)
    {
      Assert(width > 0, dealii::ExcMessage("the overlap needs a width"));
    }



    double
    BlendingWeight::distance_to_zone(const dealii::Point<3> &x) const
    {
      double distance = std::numeric_limits<double>::max();
      for (const auto &box : pd_zone)
        {
          double d2 = 0;
          for (unsigned int d = 0; d < 3; ++d)
            {
              const double outside = std::max(
                {box.lower_bound(d) - x[d], 0., x[d] - box.upper_bound(d)});
              d2 += outside * outside;
            }
          distance = std::min(distance, std::sqrt(d2));
        }
      return distance;
    }



    double
    BlendingWeight::value(const dealii::Point<3> &x) const
    {
      const double s = distance_to_zone(x) / width;
      return s >= 1 ? 0. : 1. - profile_derivative(profile, s);
    }
  } // namespace Coupling
} // namespace perideal
