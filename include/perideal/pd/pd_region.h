#ifndef perideal_pd_pd_region_h
#define perideal_pd_pd_region_h

#include <perideal/damage/bond_failure.h>
#include <perideal/geometry/boundary_conditions.h>
#include <perideal/geometry/scene.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/pd/bond_breaking.h>
#include <perideal/pd/correspondence_model.h>
#include <perideal/pd/fragments.h>
#include <perideal/pd/ghost_exchange.h>
#include <perideal/pd/pd_parameters.h>
#include <perideal/pd/subdomain.h>
#include <perideal/time_integration/region.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>

#include <memory>
#include <vector>

namespace perideal
{
  namespace PD
  {
    /**
     * The peridynamic part of the body: the scene's cells of the pd zone
     * become nodes, the correspondence model gives the forces and the
     * damage criteria break bonds. Its unknowns are three per owned node,
     * with nodal force V_i f_i and mass rho V_i; the integrator advances
     * them, this class provides the phases of the force computation.
     */
    class PeridynamicRegion : public TimeIntegration::Region
    {
    public:
      /** Declare the subsections only this region reads. */
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /**
       * Read the parameters and build nodes, bonds, ghosts, boundary
       * condition and probe sets. All input errors are raised here, before
       * the first step, on every process alike. With a @p subdomain only
       * its cells become nodes, weighted and slaved as it says, and the
       * probes are its probe points (coupling).
       */
      PeridynamicRegion(dealii::ParameterHandler &prm,
                        dealii::TimerOutput      &timer,
                        const MPI_Comm            comm      = MPI_COMM_WORLD,
                        const Subdomain          *subdomain = nullptr);

      std::string
      name() const override
      {
        return "pd";
      }
      std::string
      size_summary() const override;
      double
      stable_time_step(dealii::ConditionalOStream &out) const override;
      double
      wave_speed() const override;
      TimeIntegration::StateView
      state() override;
      const std::vector<TimeIntegration::PrescribedComponents> &
      prescribed_motion() const override
      {
        return prescribed;
      }
      void
      set_initial_conditions() override;
      void
      evaluate_body_force(const double t) override;
      /** Current positions and the ghosts' positions and velocities. */
      void
      update_configuration() override;
      /** Shape tensors, F, R, V, critical values, force state at t = 0. */
      void
      initialize_forces() override;
      /** Eq. 14: F and its rate. */
      void
      compute_kinematics() override;
      /** Eq. 15-27 and the constitutive model. */
      void
      update_stresses(const double dt) override;
      /** The damage criteria, then K and detachment where bonds broke. */
      void
      break_bonds() override;
      /** Eq. 10 with eq. 32: the force state, times the node volumes. */
      void
      compute_forces(const double t) override;
      /** Stress work plus the energy of the zero-energy-mode control. */
      double
      strain_energy() const override;
      /** The stress work of now plus the control energy of the latest
       * strain_energy(): the control energy is the one part that needs a
       * pass over the bonds (6% of a step where it rides on the force
       * loop). */
      double
      strain_energy_estimate() const override;
      void
      request_strain_energy(const bool exact = true) override
      {
        energy_requested = exact;
      }
      void
      request_complete_failure_check() override
      {
        complete_check_requested = true;
      }
      /** Broken bonds, damaged nodes and fragments (the fragments are
       * kept for the fields). */
      TimeIntegration::DamageStatistics
      damage_statistics() override;
      std::vector<TimeIntegration::ProbeSample>
      probe_samples() const override;
      void
      field_frame(TimeIntegration::FieldFrame &frame) const override;
      std::string
      describe_node(const unsigned int k) const override;
      std::vector<std::string>
      warnings() const override;
      double
      stable_time_step_ratio() override;
      void
      save_state(Base::ArchiveWriter &out) const override;
      /** Nodes are matched by global id: a checkpoint of any number of
       * processes resumes on any other. */
      void
      load_state(const TimeIntegration::CheckpointSource &source) override;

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
      /** Broken bonds (undirected) of the whole body so far. */
      unsigned long
      n_broken_bonds() const
      {
        return breaking.n_broken_bonds();
      }
      /** The fragments found at the latest damage_statistics(). */
      const Fragments &
      get_fragments() const
      {
        return fragments;
      }
      /** The owned nodes of the scene's @p zone. */
      std::vector<unsigned int>
      nodes_in_zone(const Geometry::Zone zone) const
      {
        return PD::nodes_in_zone(model->get_nodes(), zone);
      }
      /** Probe sample of owned node @p i. */
      TimeIntegration::ProbeSample
      sample(const unsigned int i) const;
      /** The same with its damage given (a field frame's, kept while no
       * bond breaks). */
      TimeIntegration::ProbeSample
      sample(const unsigned int i, const double damage) const;

      /** @name Coupling */
      /** @{ */
      /** The owned slaved nodes (local indices, ascending). */
      std::vector<unsigned int>
      slaved_nodes() const;
      /** Nodal forces V_i f_i of the owned nodes, three per node [N]. */
      const std::vector<double> &
      nodal_force() const
      {
        return force;
      }
      /** @} */

    private:
      /** Displacements and velocities of the ghost nodes from their
       * owners, and the ghosts' positions from them. */
      void
      exchange_ghost_motion();

      /** This process's part of the stress work, sum V w (alpha V when
       * coupled). */
      double
      stress_work() const;

      /**
       * The nodes of process @p rank from the node list of the whole body,
       * which every process builds from the scene's mesh (mesh files,
       * refined meshes and coupled scenes; a box lattice alone needs none,
       * see create_lattice_nodes()). Coupled: the nodes of @p subdomain,
       * the slaved ones owned where their finite element cell is.
       */
      NodeSet
      create_distributed_nodes(const Subdomain   *subdomain,
                               const unsigned int rank,
                               const unsigned int n_ranks) const;

      dealii::TimerOutput          &timer;
      const MPI_Comm                comm;
      Geometry::Scene               scene;
      Materials::MaterialParameters material;
      /** Horizon factor below which families at surfaces are too small
       * for a well-conditioned K (a warning). */
      static constexpr double minimum_comfortable_horizon_factor = 2;
      /** The warnings of set-up: material, horizon factor, the
       * worst-conditioned shape tensor (collective). */
      void
                   find_setup_warnings();
      PDParameters pd_parameters;
      /** The smallest node_time_step() of all processes at the start, and
       * the ratio of stable_time_step_ratio() with the broken bonds it was
       * computed for. */
      double        initial_node_time_step = 0;
      double        time_step_ratio        = 1;
      unsigned long broken_at_ratio        = 0;
      /** Found at set-up, see warnings(). */
      std::vector<std::string>              setup_warnings;
      Geometry::InitialConditionParameters  initial;
      Geometry::BoundaryConditionParameters boundary;
      Damage::BondFailure                   failure;
      std::unique_ptr<CorrespondenceModel>  model;
      std::unique_ptr<GhostExchange>        ghosts;

      std::vector<TimeIntegration::PrescribedComponents> prescribed;
      std::vector<std::uint8_t>                          prescribed_component;
      std::vector<unsigned int>                          probe_nodes;

      /** Nodal force V_i f_i [N], mass rho V_i and its inverse, per owned
       * component. */
      std::vector<double> force, mass, inverse_mass;
      /** Body force per unit mass at the current step, per owned
       * component (empty until the first step). */
      std::vector<double> body_acceleration;

      BondBreaking      breaking;
      Fragments         fragments;
      FragmentWorkspace fragment_workspace;
      /** Damaged nodes (all processes) at the latest damage_statistics()
       * that searched, and the broken bonds then. */
      unsigned long damaged_nodes    = 0;
      unsigned long broken_at_damage = 0;
      bool          damage_known     = false;
      /** The damage of each owned node as the field frames write it, and
       * the broken bonds (all processes) it was computed at. Bonds only
       * break, so an unchanged count is an unchanged field: the frames
       * pass over the families only when bonds broke since the last one.
       * Empty when unknown. A cache of const data, hence mutable;
       * load_state() drops it. */
      mutable std::vector<float> frame_damage;
      mutable unsigned long      broken_at_frame_damage = 0;
      /** Coupled: the components of the slaved nodes' bonds, which cannot
       * break, for the fragment search; dropped (empty) once a node is
       * detached, which breaks bonds of any kind. */
      std::unique_ptr<PermanentComponents> permanent_bonds;
      bool                                 permanent_bonds_valid = true;
      /** Family sums of the control energy from the latest forces, valid
       * while energy_current (see request_strain_energy()). */
      std::vector<double> stabilization_sums;
      bool                energy_requested = false;
      bool                energy_current   = false;
      /** This process's control energy at the latest strain_energy(). */
      mutable double latest_control_energy = 0;

      /** Coupled: part of a Subdomain, with slaved[l] per local node. */
      const bool                coupled;
      std::vector<std::uint8_t> slaved;
      bool                      overlap_warning_given = false;
      /** The step under way tests the bonds between two slaved nodes too
       * (they never break: only the overlap figures need them) and
       * computes F at the inert nodes (see CorrespondenceModel::inert).
       * Only the time loop asks, at fixed steps, so that a resumed run
       * tests what the uninterrupted one tests. */
      bool complete_check_requested = false;
      /** Time of the latest forces and of the configuration after it. */
      double time_of_forces = 0, time_of_configuration = 0;
    };
  } // namespace PD
} // namespace perideal

#endif
