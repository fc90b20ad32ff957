#ifndef perideal_geometry_region_h
#define perideal_geometry_region_h

#include <deal.II/base/point.h>

#include <string>

namespace perideal
{
  namespace Geometry
  {
    /**
     * A set of points chosen by position: everything, a box (closed,
     * widened by a tolerance) or a plane (points within a tolerance of it).
     * Used to pick the nodes of a boundary condition.
     */
    class Region
    {
    public:
      /**
       * Parse a description: "all", "box x0,y0,z0,x1,y1,z1" or
       * "plane px,py,pz,nx,ny,nz". Throws a message naming @p parameter_name
       * if the text is malformed.
       */
      static Region
      parse(const std::string &text,
            const double       tolerance,
            const std::string &parameter_name);

      /** Whether @p p belongs to the region. */
      bool
      contains(const dealii::Point<3> &p) const;

      /** The text the region was parsed from. */
      const std::string &
      description() const
      {
        return text;
      }

    private:
      enum class Kind
      {
        all,
        box,
        plane
      };
      Kind                 kind = Kind::all;
      dealii::Point<3>     a, b; // box corners, or plane point and normal
      dealii::Tensor<1, 3> normal;
      double               tolerance = 0;
      std::string          text;
    };
  } // namespace Geometry
} // namespace perideal

#endif
