#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/fem/fe_parameters.h>
#include <perideal/geometry/boundary_conditions.h>

#include <algorithm>
#include <cctype>
#include <string>

namespace perideal
{
  namespace FEM
  {
    void
    FEParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      const FEParameters      defaults;
      const TractionCondition traction_defaults;
      prm.enter_subsection("Finite elements");
      // Integer() without bounds: the range is checked in parse_parameters()
      // so that the message says what is supported.
      prm.declare_entry("Polynomial degree",
                        std::to_string(defaults.degree),
                        Integer(),
                        "Degree p of the Lagrange elements FE_Q(p) for each "
                        "displacement component, 1 ... 4. The mass is lumped "
                        "by row sums (p = 1) or Gauss-Lobatto nodal "
                        "quadrature (p >= 2).");
      prm.declare_entry("Material law",
                        defaults.law == Law::st_venant_kirchhoff ?
                          "St Venant-Kirchhoff" :
                          "linear elastic",
                        Selection("linear elastic|St Venant-Kirchhoff"),
                        "linear elastic: small strain, sigma = lambda tr(eps) "
                        "I + 2 mu eps. St Venant-Kirchhoff: total Lagrangian, "
                        "S = lambda tr(E) I + 2 mu E with the Green strain E, "
                        "exact for large rotations. Both use the Material "
                        "subsection's density, Young's modulus and Poisson's "
                        "ratio.");
      prm.declare_entry(
        "Internal force kernel",
        "auto",
        Selection("auto|matrix-free|cell loop"),
        "How the internal force is evaluated, with the same result to "
        "round-off: 'matrix-free' (deal.II's MatrixFree/FEEvaluation, sum "
        "factorisation), 'cell loop' (shared element stiffness matrices for "
        "the linear law without damping, stored gradients per quadrature "
        "point otherwise), or 'auto': the cell loop for p = 1 and for the "
        "undamped linear law at p = 2, matrix-free otherwise (the faster "
        "with a deal.II built without vectorisation, as Debian's; "
        "doc/performance.md).");
      prm.declare_entry("Refinement boxes",
                        Base::to_string(defaults.refinement_boxes),
                        Anything(),
                        "Boxes 'x0,y0,z0,x1,y1,z1' separated by ';' [m]: "
                        "cells whose centre lies inside one are refined "
                        "Box refinements times (hanging nodes are "
                        "constrained).");
      prm.declare_entry("Box refinements",
                        std::to_string(defaults.box_refinements),
                        Integer(0, 6),
                        "How many times the cells in the refinement boxes "
                        "are refined.");
      prm.declare_entry("Stiffness damping",
                        Base::to_string(defaults.stiffness_damping),
                        Double(0),
                        "Stiffness-proportional damping beta [s]: the "
                        "stress gets beta C : sym(grad v). 0: off. It lowers "
                        "the stable step (not included in the estimate).");
      prm.declare_entry("Bulk viscosity linear",
                        Base::to_string(defaults.bulk_viscosity_linear),
                        Double(0),
                        "Linear bulk viscosity coefficient (typ. 0.06): "
                        "pressure rho h c b1 |tr D| in compression. 0: off.");
      prm.declare_entry("Bulk viscosity quadratic",
                        Base::to_string(defaults.bulk_viscosity_quadratic),
                        Double(0),
                        "Quadratic bulk viscosity coefficient (typ. 1.5): "
                        "pressure rho h^2 b2 (tr D)^2 in compression. 0: off.");
      for (unsigned int c = 1; c <= max_tractions; ++c)
        {
          prm.enter_subsection("Traction " + std::to_string(c));
          prm.declare_entry("Boundary id",
                            std::to_string(traction_defaults.boundary_id),
                            Integer(-1),
                            "Faces with this boundary id get the traction; "
                            "-1: the faces whose centre lies in Region. For a "
                            "box the ids are 0/1 at x min/max, 2/3 at y, 4/5 "
                            "at z, 6 on notch faces.");
          prm.declare_entry("Region",
                            TractionCondition::default_region,
                            Anything(),
                            "'none', 'all', 'box ...' or 'plane ...' (see "
                            "Boundary condition N) when Boundary id = -1.");
          prm.declare_entry("Function",
                            TractionCondition::default_function,
                            Anything(),
                            "Traction [Pa] per reference area: three "
                            "expressions in x, y, z, t separated by ';'. "
                            "Checked at set-up over [0, End time]: finite "
                            "and at most 100 times Young's modulus.");
          prm.declare_entry("Function constants",
                            "",
                            Anything(),
                            "Constants for Function: 'name=value, ...'.");
          prm.leave_subsection();
        }
      prm.leave_subsection();
    }



    void
    FEParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Finite elements");
      const long p = prm.get_integer("Polynomial degree");
      require(p >= 1 && p <= 4,
              "Finite elements/Polynomial degree",
              "must be 1, 2, 3 or 4 (got " + std::to_string(p) + ")");
      degree                = static_cast<unsigned int>(p);
      law                   = prm.get("Material law") == "St Venant-Kirchhoff" ?
                                Law::st_venant_kirchhoff :
                                Law::linear_elastic;
      refinement_boxes      = Base::parse_boxes(prm.get("Refinement boxes"),
                                           "Finite elements/Refinement boxes");
      box_refinements       = prm.get_integer("Box refinements");
      stiffness_damping     = prm.get_double("Stiffness damping");
      bulk_viscosity_linear = prm.get_double("Bulk viscosity linear");
      bulk_viscosity_quadratic = prm.get_double("Bulk viscosity quadratic");
      // The cell loop's shared stiffness matrices (linear law, no damping)
      // are the fastest kernel for Q1 and Q2; otherwise sum factorisation
      // wins from Q2 on.
      const bool undamped = stiffness_damping == 0 &&
                            bulk_viscosity_linear == 0 &&
                            bulk_viscosity_quadratic == 0;
      const bool stiffness_matrices =
        law == Law::linear_elastic && undamped && degree <= 2;
      const std::string kernel = prm.get("Internal force kernel");
      matrix_free              = kernel == "matrix-free" ||
                    (kernel == "auto" && degree >= 2 && !stiffness_matrices);
      prm.leave_subsection();
    }



    void
    FEParameters::parse_tractions(dealii::ParameterHandler &prm,
                                  const double              tolerance)
    {
      tractions.clear();
      prm.enter_subsection("Finite elements");
      for (unsigned int c = 1; c <= max_tractions; ++c)
        {
          const std::string section = "Traction " + std::to_string(c);
          const std::string name    = "Finite elements/" + section;
          prm.enter_subsection(section);
          TractionCondition t;
          t.name              = name;
          t.boundary_id       = prm.get_integer("Boundary id");
          const std::string r = prm.get("Region");
          std::string       f = prm.get("Function");
          f.erase(std::remove_if(f.begin(),
                                 f.end(),
                                 [](const unsigned char c) {
                                   return std::isspace(c);
                                 }),
                  f.end());
          std::string none = TractionCondition::default_function;
          none.erase(std::remove(none.begin(), none.end(), ' '), none.end());
          if (t.boundary_id < 0 && r == TractionCondition::default_region &&
              f != none)
            throw InputError(name + "/Region",
                             "the traction has a Function but no faces: give "
                             "a Boundary id or a Region");
          if (t.boundary_id >= 0 || r != TractionCondition::default_region)
            {
              if (t.boundary_id < 0)
                t.region =
                  Geometry::Region::parse(r, tolerance, name + "/Region");
              t.function = Base::make_function(
                prm.get("Function"),
                Base::parse_constants(prm.get("Function constants"),
                                      name + "/Function constants"),
                3,
                name + "/Function");
              tractions.push_back(std::move(t));
            }
          prm.leave_subsection();
        }
      prm.leave_subsection();
    }



    void
    FEParameters::check_traction_values(
      const std::vector<dealii::Point<3>> &points,
      const Geometry::ValueBounds         &bounds) const
    {
      for (const TractionCondition &t : tractions)
        Geometry::check_function_values(
          *t.function,
          {{true, true, true}},
          Geometry::points_in(points, t.region, t.boundary_id, bounds),
          bounds.end_time,
          bounds.traction,
          "Pa",
          "100 times Young's modulus",
          t.name + "/Function");
    }
  } // namespace FEM
} // namespace perideal
