#ifndef perideal_pd_pd_problem_h
#define perideal_pd_pd_problem_h

#include <perideal/damage/bond_failure.h>
#include <perideal/damage/fragments.h>
#include <perideal/geometry/boundary_conditions.h>
#include <perideal/geometry/scene.h>
#include <perideal/io/point_output.h>
#include <perideal/io/result_tables.h>
#include <perideal/io/run_parameters.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/pd/correspondence_model.h>
#include <perideal/pd/ghost_exchange.h>
#include <perideal/pd/pd_parameters.h>
#include <perideal/time_integration/explicit_problem.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <memory>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * A body that is peridynamic everywhere: the scene's cells become
     * nodes, the correspondence model gives the forces, the damage module
     * breaks bonds, and boundary conditions, probes and output complete the
     * problem that the common explicit time loop advances.
     */
    class PeridynamicProblem : public TimeIntegration::ExplicitProblem
    {
    public:
      /** Declare every subsection this problem reads. */
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read the parameters and build nodes, bonds and node sets. All input
       * errors are raised here, before the first step.
       */
      PeridynamicProblem(dealii::ParameterHandler &prm,
                         const IO::RunParameters  &run,
                         dealii::TimerOutput      &timer,
                         const MPI_Comm            comm = MPI_COMM_WORLD);

      std::string
      size_summary() const override;
      double
      stable_time_step(dealii::ConditionalOStream &out) const override;
      void
      initialize(const double dt) override;
      void
      advance(const double time, const double dt) override;
      TimeIntegration::StabilityReport
      check_stability() const override;
      void
      write_output(const unsigned int step,
                   const double       time,
                   const double       dt,
                   const double       wall_time) override;

      /** The correspondence body (tests inspect it). */
      CorrespondenceModel &
      get_model()
      {
        return *model;
      }
      const Damage::BondFailure &
      get_bond_failure() const
      {
        return failure;
      }
      /** The fragments found at the latest output step. */
      const Damage::Fragments &
      get_fragments() const
      {
        return fragments;
      }
      /** Probe sample of node @p i. */
      IO::ProbeSample
      sample(const unsigned int i) const;

      /** Kinetic energy at the current time (steps of @p dt); this and
       * the other energies are sums over all processes (collective). */
      double
      kinetic_energy(const double dt) const;
      /** Stress work plus the energy of the zero-energy-mode control. */
      double
      strain_energy() const;
      /** Work of the boundary conditions and body forces so far. */
      double
      external_work() const;

    private:
      /** Shape tensors, F, R, V and force operators of the current state,
       * with the ghosts brought up to date; input errors are collective. */
      void
      initialize_model();

      /** Impose the boundary conditions at time @p t on u and v. */
      void
      apply_boundary_conditions(const double t, const double dt);

      /** Kinematics, stress, failure and forces at the current state. */
      void
      compute_forces(const double dt);

      /** Fields of all nodes to VTU/HDF5. */
      void
      write_fields(const double time);

      const IO::RunParameters              &run;
      dealii::TimerOutput                  &timer;
      const MPI_Comm                        comm;
      const bool                            root;
      Geometry::Scene                       scene;
      Materials::MaterialParameters         material;
      PDParameters                          pd_parameters;
      Geometry::InitialConditionParameters  initial;
      Geometry::BoundaryConditionParameters boundary;
      Damage::BondFailure                   failure;
      std::unique_ptr<CorrespondenceModel>  model;
      std::unique_ptr<GhostExchange>        ghosts;

      /** Per condition, the owned nodes it acts on. */
      std::vector<std::vector<unsigned int>> bc_nodes;
      /** Per node, bit d set if component d is prescribed. */
      std::vector<std::uint8_t> prescribed;
      std::vector<unsigned int> probe_nodes;
      /** Body force per unit mass at the current step, per owned node. */
      std::vector<dealii::Tensor<1, 3>> body_acceleration;

      double       work_external   = 0;
      double       next_field_time = 0;
      double       max_speed       = 0;
      unsigned int step_count      = 0;

      IO::ProbeTable                   probes;
      IO::StatisticsTable              statistics;
      std::unique_ptr<IO::PointOutput> field_output;
      /** Fragments at the latest output step (rank 0), for the fields. */
      Damage::Fragments fragments;
    };
  } // namespace PD
} // namespace perideal

#endif
