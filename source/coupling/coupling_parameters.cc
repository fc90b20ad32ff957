#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/coupling/coupling_parameters.h>

#include <cmath>
#include <sstream>

namespace perideal
{
  namespace Coupling
  {
    void
    CouplingParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Anything;
      const CouplingParameters defaults;
      prm.enter_subsection("Coupling");
      prm.declare_entry("PD zone",
                        "",
                        Anything(),
                        "Boxes where the body is peridynamic alone, separated "
                        "by ';', each x0,y0,z0,x1,y1,z1 [m] (Simulation/Model "
                        "= coupled). Outside them an overlap of finite "
                        "elements and peridynamic nodes follows, then a ghost "
                        "layer one horizon wide, then finite elements alone. "
                        "Notches must lie inside the zone.");
      prm.declare_entry("Overlap width",
                        Base::to_string(defaults.overlap_horizons),
                        Anything(),
                        "Width of the overlap in horizons (at least 1). The "
                        "ghost forces of an affine field fall like the cube "
                        "of this width.");
      prm.declare_entry("Blending profile",
                        "quintic",
                        dealii::Patterns::Selection("linear|cubic|quintic"),
                        "The weight alpha across the overlap: linear (C0), "
                        "cubic (C1) or quintic (C2).");
      prm.declare_entry("FE subdivisions",
                        "1, 1, 1",
                        Anything(),
                        "Coarse finite element cells along x, y, z of the box; "
                        "every face of the PD zone inside the body must lie on "
                        "this grid.");
      prm.declare_entry("FE refinements",
                        std::to_string(defaults.fe_refinements),
                        dealii::Patterns::Integer(0, 8),
                        "Refinement steps of the finite element mesh towards "
                        "the PD zone: each refines the cells within the "
                        "overlap, the ghost layer and one horizon more of it, "
                        "so that the cells there approach the node spacing.");
      prm.leave_subsection();
    }



    void
    CouplingParameters::parse_parameters(dealii::ParameterHandler &prm,
                                         const Geometry::Scene    &scene,
                                         const double              horizon)
    {
      prm.enter_subsection("Coupling");
      pd_zone = Base::parse_boxes(prm.get("PD zone"), "Coupling/PD zone");
      overlap_horizons = Base::parse_doubles(prm.get("Overlap width"),
                                             "Coupling/Overlap width",
                                             1)[0];
      profile =
        parse_profile(prm.get("Blending profile"), "Coupling/Blending profile");
      const std::vector<double> n =
        Base::parse_doubles(prm.get("FE subdivisions"),
                            "Coupling/FE subdivisions",
                            3);
      fe_subdivisions.clear();
      for (const double x : n)
        {
          require(x >= 1 && x == std::floor(x) && x < 1e6,
                  "Coupling/FE subdivisions",
                  "must be three positive integers");
          fe_subdivisions.push_back(static_cast<unsigned int>(x));
        }
      fe_refinements = prm.get_integer("FE refinements");
      prm.leave_subsection();

      require(scene.is_box(),
              "Geometry/Mesh source",
              "must be box for Simulation/Model = coupled");
      require(!pd_zone.empty(),
              "Coupling/PD zone",
              "must name at least one box for Simulation/Model = coupled");
      require(overlap_horizons >= 1 && overlap_horizons <= 100,
              "Coupling/Overlap width",
              "must be at least 1 horizon (and at most 100); it is " +
                Base::to_string(overlap_horizons));

      const dealii::BoundingBox<3> body = scene.get_box();
      const double                 band = (overlap_horizons + 1) * horizon;
      const double tol = 1e-9 * (body.get_boundary_points().second -
                                 body.get_boundary_points().first)
                                  .norm();
      // A zone may reach beyond the body (full width: -1 ... 1); it is
      // clipped to it, and must overlap it.
      for (auto &zone : pd_zone)
        {
          dealii::Point<3> lo, hi;
          for (unsigned int d = 0; d < 3; ++d)
            {
              lo[d] = std::max(zone.lower_bound(d), body.lower_bound(d));
              hi[d] = std::min(zone.upper_bound(d), body.upper_bound(d));
              if (hi[d] - lo[d] <= tol)
                {
                  std::ostringstream msg;
                  msg << "the box " << Base::to_string({zone});
                  if (zone.upper_bound(d) - zone.lower_bound(d) <= tol)
                    msg << " has no width along axis " << d
                        << " (lower and upper corner " << zone.lower_bound(d)
                        << " m)";
                  else
                    msg << " lies outside the body, whose extent along axis "
                        << d << " is [" << body.lower_bound(d) << ", "
                        << body.upper_bound(d) << "] m";
                  throw InputError("Coupling/PD zone", msg.str());
                }
            }
          zone = dealii::BoundingBox<3>(std::make_pair(lo, hi));
        }

      bool has_inner_face = false;
      for (const auto &zone : pd_zone)
        for (unsigned int d = 0; d < 3; ++d)
          {
            const double lo = zone.lower_bound(d), hi = zone.upper_bound(d);
            const double body_lo = body.lower_bound(d),
                         body_hi = body.upper_bound(d);
            // Every face inside the body needs the overlap and the ghost
            // layer beyond it, and the coarse grid on it.
            const double h = (body_hi - body_lo) / fe_subdivisions[d];
            for (const double face : {lo, hi})
              {
                const bool lower = face == lo;
                if (std::abs(face - (lower ? body_lo : body_hi)) < tol)
                  continue;
                has_inner_face    = true;
                const double room = lower ? face - body_lo : body_hi - face;
                if (room < band - tol)
                  {
                    std::ostringstream msg;
                    msg << "the face at "
                        << "xyz"[d] << " = " << face << " m leaves " << room
                        << " m of body for the overlap and the ghost layer, "
                           "which need "
                        << band << " m ((Overlap width + 1) horizons)";
                    throw InputError("Coupling/PD zone", msg.str());
                  }
                const double k = (face - body_lo) / h;
                if (std::abs(k - std::round(k)) > 1e-3)
                  {
                    std::ostringstream msg;
                    msg << "the PD zone face at "
                        << "xyz"[d] << " = " << face
                        << " m is not on the coarse grid (cells of " << h
                        << " m from " << body_lo
                        << " m); choose the zone or the subdivisions so "
                           "that it is";
                    throw InputError("Coupling/FE subdivisions", msg.str());
                  }
              }
          }
      require(has_inner_face,
              "Coupling/PD zone",
              "covers the whole body: it leaves no room for the overlap and "
              "the finite elements");

      for (const auto &notch : scene.get_notches())
        {
          bool inside = false;
          for (const auto &zone : pd_zone)
            {
              bool in = true;
              for (unsigned int d = 0; d < 3; ++d)
                in = in &&
                     (notch.lower_bound(d) >= zone.lower_bound(d) - tol ||
                      notch.lower_bound(d) <= body.lower_bound(d) + tol) &&
                     (notch.upper_bound(d) <= zone.upper_bound(d) + tol ||
                      notch.upper_bound(d) >= body.upper_bound(d) - tol);
              inside = inside || in;
            }
          if (!inside)
            throw InputError("Geometry/Notches",
                             "the notch " + Base::to_string({notch}) +
                               " is not inside Coupling/PD zone: a notch "
                               "may not reach into the overlap or the "
                               "finite elements");
        }
    }
  } // namespace Coupling
} // namespace perideal
