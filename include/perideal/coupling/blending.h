#ifndef perideal_coupling_blending_h
#define perideal_coupling_blending_h

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace perideal
{
  namespace Coupling
  {
    /**
     * The profile p(s), s in [0, 1], of the blending weight across the
     * overlap (p(0) = 0 on the PD side, p(1) = 1 on the FE side):
     * linear s (C0), cubic 3 s^2 - 2 s^3 (C1, p' = 0 at both ends), quintic
     * 10 s^3 - 15 s^4 + 6 s^5 (C2, p' = p'' = 0 at both ends).
     */
    enum class Profile
    {
      linear,
      cubic,
      quintic
    };

    /** "linear", "cubic" or "quintic". */
    Profile
    parse_profile(const std::string &name, const std::string &parameter);

    /** The @p order-th derivative (0 ... 3) of p at @p s in [0, 1]. */
    double
    profile_derivative(const Profile      profile,
                       const double       s,
                       const unsigned int order = 0);

    /**
     * max |p'''| over [0, 1]: 0, 12, 60 for linear, cubic, quintic. The
     * leading ghost force of energy-based blending under an affine field is
     * about P delta^2 alpha''' / 14 per unit volume for a full family, with
     * alpha''' = p''' / L^3 across an overlap of width L, so this sets how
     * it falls with L.
     */
    double
    max_third_derivative(const Profile profile);

    /**
     * The blending weight alpha(x) of energy-based coupling: 1 in the PD
     * zone (the union of @p pd_zone), falling to 0 across an overlap of
     * width @p width outside it with the given profile, 0 beyond:
     * alpha = 1 - p(d / width), d the distance of x to the zone.
     */
    class BlendingWeight
    {
    public:
      BlendingWeight(const std::vector<dealii::BoundingBox<3>> &pd_zone,
                     const double                               width,
                     const Profile                              profile);

      /** alpha at @p x. */
      double
      value(const dealii::Point<3> &x) const;

      /** Distance of @p x to the PD zone (0 inside it). */
      double
      distance_to_zone(const dealii::Point<3> &x) const;

      double
      get_width() const
      {
        return width;
      }

    private:
      std::vector<dealii::BoundingBox<3>> pd_zone;
      double                              width;
      Profile                             profile;
    };
  } // namespace Coupling
} // namespace perideal

#endif
