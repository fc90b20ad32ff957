#ifndef perideal_time_integration_region_h
#define perideal_time_integration_region_h

#include <perideal/base/binary_archive.h>
#include <perideal/base/huge_pages.h>
#include <perideal/time_integration/field_frame.h>
#include <perideal/time_integration/prescribed_motion.h>
#include <perideal/time_integration/state_view.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace perideal
{
  namespace TimeIntegration
  {
    /** What a probe reports at one output time (SI units, global frame). */
    struct ProbeSample
    {
      /** Reference position of the node (PD) or the requested point (FE). */
      dealii::Point<3>              position;
      dealii::Tensor<1, 3>          displacement;
      dealii::Tensor<1, 3>          velocity;
      dealii::SymmetricTensor<2, 3> stress; ///< Cauchy stress
      dealii::SymmetricTensor<2, 3> strain; ///< Lagrangian (Green) strain
      double                        von_mises = 0;
      double                        damage    = 0;
    };

    /** Damage figures of a region at an output step (sums over all
     * processes; zero where a region cannot break). */
    struct DamageStatistics
    {
      unsigned long broken_bonds  = 0;
      unsigned long damaged_nodes = 0;
      unsigned long fragments     = 0;
      /** Bonds that may not break (overlap, ghost layer) at their
       * criterion in the latest step. */
      unsigned long overlap_critical_bonds = 0;
    };

    /**
     * Where a region reads its part of a checkpoint: the files written by
     * the @p n_writers processes of the run that wrote it.
     */
    struct CheckpointSource
    {
      unsigned int n_writers = 0;
      /** This process's rank in the run that wrote the checkpoint, if the
       * partition is the same (same number of processes), else -1. */
      int same_partition_writer = -1;
      /** The verified file of writer @p w for this region. */
      std::function<Base::ArchiveReader(unsigned int w)> open;
    };

    /**
     * A part of the body with unknowns of its own (the peridynamic nodes,
     * the finite element mesh): what the integrator and the time loop need
     * of it. The forces of a step come in phases that the loop calls in
     * this order, so that a coupling can act between them: configuration
     * (positions, ghosts, constraints after u and v changed), kinematics,
     * stress update, bond failure, forces. A phase a region does not have
     * does nothing.
     */
    class Region
    {
    public:
      virtual ~Region() = default;

      /** "pd" or "fe": the prefix of its statistics columns and files. */
      virtual std::string
      name() const = 0;

      /** One line per item describing the region for the header. */
      virtual std::string
      size_summary() const = 0;

      /** Print the stable step estimates and return the smallest. */
      virtual double
      stable_time_step(dealii::ConditionalOStream &out) const = 0;

      /** The current stable estimate over the one at the start (<= 1 once
       * broken bonds have made families stiffer; collective, called after
       * every step). */
      virtual double
      stable_time_step_ratio()
      {
        return 1.;
      }

      /** Dilatational wave speed [m/s], the scale of the runaway check. */
      virtual double
      wave_speed() const = 0;

      /** The unknowns (valid until the region is rebuilt). */
      virtual StateView
      state() = 0;

      /** The boundary conditions' shares in this region. */
      virtual const std::vector<PrescribedComponents> &
      prescribed_motion() const = 0;

      /** u and v of the initial conditions at t = 0. */
      virtual void
      set_initial_conditions() = 0;

      /** The body force per unit mass at time @p t into the state. */
      virtual void
      evaluate_body_force(const double /*t*/)
      {}

      /** After u and v changed: positions, ghosts, hanging nodes. */
      virtual void
      update_configuration() = 0;

      /** Everything the forces at t = 0 need (shape tensors, critical
       * values), then those forces. */
      virtual void
      initialize_forces() = 0;

      /** Kinematics of the current configuration (PD: F and its rate). */
      virtual void
      compute_kinematics()
      {}

      /** Stresses over a step of @p dt (PD: the objective update). */
      virtual void
      update_stresses(const double /*dt*/)
      {}

      /** Break the bonds whose criterion is reached. */
      virtual void
      break_bonds()
      {}

      /** Nodal forces of the current state at time @p t. */
      virtual void
      compute_forces(const double t) = 0;

      /** Strain energy, sum over all processes (collective). */
      virtual double
      strain_energy() const = 0;

      /** The strain energy for the energy check between its exact
       * balances (collective): strain_energy() where that costs no pass of
       * its own; a region whose exact figure has a part that needs a pass
       * over its bonds may take that part from its latest strain_energy().
       */
      virtual double
      strain_energy_estimate() const
      {
        return strain_energy();
      }

      /** The next compute_forces() is that of an output step or of a step
       * the energy check watches: a region may evaluate its strain energy
       * along with the forces there, for strain_energy() to return until
       * the configuration changes. With @p exact false, only
       * strain_energy_estimate() is asked for at that step. */
      virtual void
      request_strain_energy(const bool exact = true)
      {
        (void)exact;
      }

      /** The next break_bonds() tests every bond, also those that never
       * break (a coupling's overlap), for the figures of an output step;
       * otherwise a region may pass over bonds that cannot break. */
      virtual void
      request_complete_failure_check()
      {}

      /** Damage figures (collective). */
      virtual DamageStatistics
      damage_statistics()
      {
        return {};
      }

      /** Samples at the probe points (collective; valid on rank 0). */
      virtual std::vector<ProbeSample>
      probe_samples() const = 0;

      /** The fields of this process's part into @p frame, whose storage
       * is reused from frame to frame (collective). */
      virtual void
      field_frame(FieldFrame &frame) const = 0;

      /** What the scene asks of the method beyond its comfortable range
       * (each naming the parameter that sets it), found at set-up; the
       * same on every process. */
      virtual std::vector<std::string>
      warnings() const
      {
        return {};
      }

      /**
       * Checkpoint: write everything of this process's part that the next
       * step needs and set-up does not recompute to the same bits (the
       * unknowns, the forces of the current step, the history of the
       * material points, the bonds' states, local_external_work).
       */
      virtual void
      save_state(Base::ArchiveWriter &out) const = 0;
      /** Restart: after set-up and initialize_forces(), replace the state
       * by that of the checkpoint (collective). Throws a
       * std::runtime_error if the checkpoint cannot be read here. */
      virtual void
      load_state(const CheckpointSource &source) = 0;
      /** Where node @p k of the state is, for messages ("node 12 at
       * (x, y, z)"). */
      virtual std::string
      describe_node(const unsigned int k) const = 0;

      /** Work of the body force, applied forces and reactions on this
       * process's components so far; the integrator adds to it. */
      double local_external_work = 0;
    };



    /**
     * A join of two regions in which one follows the other: the motion of
     * some of the follower's nodes is imposed from the source region right
     * after the source's configuration is updated (and before the
     * follower's), and the forces on those nodes go back to the source's
     * unknowns after all forces are computed.
     */
    class Link
    {
    public:
      virtual ~Link() = default;

      /** The region whose motion is imposed. */
      virtual const Region &
      source() const = 0;

      /** u and v of the follower's slaved nodes from the source. */
      virtual void
      impose_motion() = 0;

      /** The slaved nodes' forces onto the source's unknowns. */
      virtual void
      transfer_forces() = 0;
    };
  } // namespace TimeIntegration
} // namespace perideal

#endif
