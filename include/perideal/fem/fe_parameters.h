#ifndef perideal_fem_fe_parameters_h
#define perideal_fem_fe_parameters_h

#include <perideal/geometry/boundary_conditions.h>
#include <perideal/geometry/region.h>

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/function_parser.h>
#include <deal.II/base/parameter_handler.h>

#include <memory>
#include <string>
#include <vector>

namespace perideal
{
  namespace FEM
  {
    /** A prescribed traction (force per reference area) on boundary faces. */
    struct TractionCondition
    {
      /** Faces with this boundary id, or -1 to select faces by region. */
      int boundary_id = -1;
      /** Faces whose centre lies in this region (if boundary_id < 0). */
      Geometry::Region region;
      /** The declared Region: "none" leaves the subsection unused (a Region
       * has no "none", so the text is kept here). */
      static constexpr const char *default_region = "none";
      /** t(x, y, z, t) [Pa], three components. */
      std::shared_ptr<dealii::FunctionParser<3>> function;
      /** The declared Function: no traction. */
      static constexpr const char *default_function = "0; 0; 0";
      /** The subsection it came from, for messages. */
      std::string name;

      /** Whether the traction loads the boundary face with id @p id and
       * centre @p centre. */
      bool
      loads(const unsigned int id, const dealii::Point<3> &centre) const
      {
        return boundary_id >= 0 ? id == static_cast<unsigned int>(boundary_id) :
                                  region.contains(centre);
      }
    };

    /**
     * The subsection "Finite elements": discretisation, material law,
     * refinement, damping, tractions.
     */
    struct FEParameters
    {
      static constexpr unsigned int max_tractions = 3;

      /** Declare "Finite elements". */
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /** Read and check them; errors name the parameter. */
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** Parse the traction functions and regions; @p tolerance [m] widens
       * the regions. Called once the mesh size is known. */
      void
      parse_tractions(dealii::ParameterHandler &prm, const double tolerance);

      /** Check the tractions at those of @p points on their faces over
       * [0, end time]: finite and at most the traction bound. */
      void
      check_traction_values(const std::vector<dealii::Point<3>> &points,
                            const Geometry::ValueBounds         &bounds) const;

      /** Polynomial degree p of FE_Q(p) (1 ... 4). */
      unsigned int degree = 1;

      enum class Law
      {
        linear_elastic,
        st_venant_kirchhoff
      };
      /** Small-strain linear elasticity or total-Lagrangian St. Venant-
       * Kirchhoff (exact under large rotations). */
      Law law = Law::linear_elastic;
      /**
       * Whether the internal force goes through MatrixFree
       * (MatrixFreeInternalForce) or the cell loop (InternalForce); the
       * two agree to round-off. "auto": the cell loop for p = 1, and for
       * p = 2 with the linear law without damping (its shared element
       * stiffness matrices); matrix-free otherwise, where sum
       * factorisation pays even with a deal.II that batches one cell
       * (Debian's is built without vectorisation).
       */
      bool matrix_free = false;

      /** Cells whose centre lies in one of these boxes are refined. */
      std::vector<dealii::BoundingBox<3>> refinement_boxes;
      /** How many times the cells in the refinement boxes are refined. */
      unsigned int box_refinements = 0;

      /** Stiffness-proportional (Rayleigh) damping coefficient beta [s]:
       * sigma += beta C : sym(grad v). */
      double stiffness_damping = 0;
      /** Linear and quadratic bulk viscosity coefficients (von Neumann-
       * Richtmyer / Wilkins), applied in compression only. */
      double bulk_viscosity_linear    = 0;
      double bulk_viscosity_quadratic = 0;

      std::vector<TractionCondition> tractions;
    };
  } // namespace FEM
} // namespace perideal

#endif
