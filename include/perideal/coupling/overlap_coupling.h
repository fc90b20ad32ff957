#ifndef perideal_coupling_overlap_coupling_h
#define perideal_coupling_overlap_coupling_h

#include <perideal/coupling/blending.h>
#include <perideal/coupling/coupling_parameters.h>
#include <perideal/fem/fe_region.h>
#include <perideal/fem/subdomain.h>
#include <perideal/geometry/scene.h>
#include <perideal/pd/pd_region.h>
#include <perideal/pd/subdomain.h>
#include <perideal/time_integration/region.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/timer.h>

#include <memory>
#include <vector>

namespace perideal
{
  namespace Coupling
  {
    /**
     * Energy-based blending of a peridynamic zone with a finite element
     * mesh (../shared/DESIGN.md section 2). The body's energy is
     * sum_i alpha_i V_i W_i + int (1 - alpha) W, its mass blended alike.
     * Peridynamic nodes of the overlap (0 < alpha < 1) and of the ghost
     * layer one horizon beyond it (alpha = 0, so that every node with
     * alpha > 0 has its whole family) are slaved: u_i = sum_a N_a(X_i) u_a
     * and v alike, with the shape functions of the finite element cell
     * that holds X_i, and their forces go to the finite element unknowns
     * through the transpose N^T; their masses alpha_i rho V_i too. The
     * operator pair is exactly transposed, so the coupled system is
     * variational and conserves energy with the central difference.
     *
     * Set up in three stages, because each region needs the previous one:
     * the finite element subdomain, then (after the finite element region
     * exists) the peridynamic subdomain with slaved nodes owned by the
     * owner of their cell, then connect().
     */
    class OverlapCoupling : public TimeIntegration::Link
    {
    public:
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /** Read "Coupling" (and the geometry, the horizon and the probes it
       * needs) and check it. */
      OverlapCoupling(dealii::ParameterHandler &prm,
                      dealii::TimerOutput      &timer,
                      const MPI_Comm            comm = MPI_COMM_WORLD);

      /** What the finite element region meshes. */
      const FEM::Subdomain &
      fe_subdomain() const
      {
        return fe_part;
      }

      /** What the peridynamic region takes, with the slaved nodes located
       * in the cells of @p fe (collective). */
      const PD::Subdomain &
      pd_subdomain(const FEM::FiniteElementRegion &fe);

      /** Interpolation of the slaved nodes and their masses onto @p fe. */
      void
      connect(PD::PeridynamicRegion &pd, FEM::FiniteElementRegion &fe);

      /** For each probe point: true if the peridynamic region samples it
       * (it lies in the PD zone), false if the finite elements do. */
      const std::vector<bool> &
      probe_in_pd() const
      {
        return probe_is_pd;
      }

      /** One line per item for the header. */
      std::string
      size_summary() const;

      /** @name TimeIntegration::Link */
      /** @{ */
      const TimeIntegration::Region &
      source() const override;
      void
      impose_motion() override;
      void
      transfer_forces() override;
      /** @} */

    private:
      dealii::TimerOutput            &timer;
      MPI_Comm                        comm;
      Geometry::Scene                 scene;
      CouplingParameters              parameters;
      double                          horizon = 0;
      double                          density = 0;
      std::unique_ptr<BlendingWeight> weight;
      FEM::Subdomain                  fe_part;
      PD::Subdomain                   pd_part;
      std::vector<bool>               probe_is_pd;

      /** Per cell of the peridynamic part claimed here: the finite element
       * cell (level, index) it sits in. */
      std::vector<std::pair<int, int>> fe_cell_of;

      PD::PeridynamicRegion    *pd = nullptr;
      FEM::FiniteElementRegion *fe = nullptr;
      /** The owned slaved nodes (local PD indices). */
      std::vector<unsigned int> slaved;
      /** Per slaved node s and cell dof k (n_dofs_per_cell of them): the
       * shape value N_k(X_s) and the dof (local index of the FE vectors);
       * component[k] is the dof's vector component. */
      unsigned int               n_cell_dofs = 0;
      std::vector<double>        shape_value;
      std::vector<unsigned int>  local_dof;
      std::vector<unsigned char> component;
      /** N^T condensed by the hanging-node constraints, per slaved node s
       * the entries transfer_offset[s] to transfer_offset[s + 1]: FE
       * vector entry (local index), factor and the PD force component it
       * takes, so that the transfer is one pass without constraint
       * look-ups. */
      std::vector<unsigned int>  transfer_offset;
      std::vector<unsigned int>  transfer_dof;
      std::vector<double>        transfer_factor;
      std::vector<unsigned char> transfer_component;
    };
  } // namespace Coupling
} // namespace perideal

#endif
