#ifndef perideal_fem_fe_region_h
#define perideal_fem_fe_region_h

#include <perideal/fem/fe_parameters.h>
#include <perideal/fem/field_frame.h>
#include <perideal/fem/internal_force.h>
#include <perideal/fem/subdomain.h>
#include <perideal/geometry/boundary_conditions.h>
#include <perideal/geometry/scene.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/time_integration/region.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/timer.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>

#include <array>
#include <memory>
#include <vector>

namespace perideal
{
  namespace FEM
  {
    /**
     * The finite element part of the body: explicit elastodynamics with
     * deal.II on a parallel::distributed::Triangulation,
     * FESystem(FE_Q(p), 3), lumped mass, matrix-free internal forces,
     * Dirichlet conditions from the shared "Boundary condition N"
     * subsections (by region or boundary id), tractions and probes. Its
     * unknowns are the locally owned dofs with their assembled forces and
     * lumped masses; hanging nodes follow their masters. The results do
     * not depend on the number of ranks (up to round-off in the order of
     * summation).
     */
    class FiniteElementRegion : public TimeIntegration::Region
    {
    public:
      /** Declare the subsections only this region reads. */
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /** Read the parameters, build mesh, dofs, constraints, mass and the
       * boundary/probe sets. All input errors are raised here. */
      FiniteElementRegion(dealii::ParameterHandler &prm,
                          dealii::TimerOutput      &timer,
                          const MPI_Comm            comm      = MPI_COMM_WORLD,
                          const Subdomain          *subdomain = nullptr);

      /** The smallest-element estimate h_min / (c_d k(p)) [s]. */
      double
      element_time_step() const;

      /** @name What the integrator and the loop see (TimeIntegration::Region)
       */
      /** @{ */
      std::string
      name() const override
      {
        return "fe";
      }
      std::string
      size_summary() const override;
      /** The element estimate and 2 / omega_max of M^-1 K by power
       * iteration; returns the latter. */
      double
      stable_time_step(dealii::ConditionalOStream &out) const override;
      double
      wave_speed() const override;
      /** The locally owned dofs with their assembled forces and lumped
       * masses; nodes are the three dofs of a support point. */
      TimeIntegration::StateView
      state() override;
      /** Internal plus traction forces at the current state and time t. */
      void
      compute_forces(const double t) override;
      /** Hanging nodes from their masters, ghost values. */
      void
      update_configuration() override;
      const std::vector<TimeIntegration::PrescribedComponents> &
      prescribed_motion() const override
      {
        return prescribed;
      }
      void
      set_initial_conditions() override;
      void
      evaluate_body_force(const double t) override;
      void
      initialize_forces() override;

      /** Samples at the points of "Probes" (collective; valid on every
       * rank). */
      std::vector<TimeIntegration::ProbeSample>
      probe_samples() const override;
      /** From the latest forces if they were asked for it and u has not
       * changed since, else a pass over the cells. */
      double
      strain_energy() const override;
      /** The strain energy rides on the force evaluation: exact at every
       * step asked for (@p exact or not). */
      void
      request_strain_energy(const bool /*exact*/ = true) override
      {
        energy_requested = true;
      }
      /** No bonds here; but in a coupling with a plastic material it warns
       * once when the (elastic) finite elements exceed the yield strength
       * where 1 - alpha >= 1/2, since they cannot yield (collective). */
      TimeIntegration::DamageStatistics
      damage_statistics() override;
      std::string
      describe_node(const unsigned int k) const override;
      void
      save_state(Base::ArchiveWriter &out) const override;
      /** The DoF numbering is that of the partition: a checkpoint resumes
       * on the number of processes that wrote it. */
      void
      load_state(const TimeIntegration::CheckpointSource &source) override;
      std::vector<std::string>
      warnings() const override
      {
        std::vector<std::string> all = material.warnings();
        all.insert(all.end(), scene.warnings().begin(), scene.warnings().end());
        return all;
      }
      void
      field_frame(TimeIntegration::FieldFrame &frame) const override;
      /** @} */

      /** @name Coupling */
      /** @{ */
      const dealii::DoFHandler<3> &
      get_dof_handler() const
      {
        return dof_handler;
      }
      const dealii::Mapping<3> &
      get_mapping() const
      {
        return mapping;
      }
      const dealii::AffineConstraints<double> &
      get_constraints() const
      {
        return constraints;
      }
      /** u and v with current ghost values (after update_configuration()). */
      const VectorType &
      get_displacement() const
      {
        return displacement;
      }
      const VectorType &
      get_velocity() const
      {
        return velocity;
      }
      /** The nodal force; a coupling adds to it after compute_forces(). */
      VectorType &
      get_force()
      {
        return force;
      }
      /** Add @p extra (compressed, the layout of the state) to the lumped
       * mass and recompute its inverse. */
      void
      add_lumped_mass(const VectorType &extra);
      /** The mesh (locally owned and ghost cells). */
      const dealii::parallel::distributed::Triangulation<3> &
      get_triangulation() const
      {
        return triangulation;
      }
      /** @} */

    private:
      /** Throw (naming Initial conditions/Displacement) if the
       * displacement inverts a cell at a quadrature point: det F <= 0. */
      void
      check_orientation() const;

      void
      make_mesh(dealii::ParameterHandler &prm, const Subdomain *subdomain);
      /** Inverse of the lumped mass (0 on constrained dofs), checked. */
      void
      invert_mass();
      void
      setup_boundary_conditions();
      void
      setup_probes(const std::vector<dealii::Point<3>> &points);
      void
      add_tractions(const double t);
      /** The damping of the input, for the force kernel. */
      DampingParameters
      damping_parameters() const;

      MPI_Comm                                        comm;
      dealii::TimerOutput                            &timer;
      Geometry::Scene                                 scene;
      Materials::MaterialParameters                   material;
      FEParameters                                    parameters;
      Geometry::InitialConditionParameters            initial;
      Geometry::BoundaryConditionParameters           boundary;
      dealii::parallel::distributed::Triangulation<3> triangulation;
      std::unique_ptr<dealii::FESystem<3>>            fe;
      dealii::MappingQ<3>                             mapping;
      dealii::DoFHandler<3>                           dof_handler;
      dealii::IndexSet                  locally_owned, locally_relevant;
      dealii::AffineConstraints<double> constraints;
      std::unique_ptr<ElasticLaw>       law;
      /** The internal force, by the kernel FEParameters names. */
      std::unique_ptr<ForceKernel> internal_force;
      double                       h_min = 0;

      VectorType displacement, velocity, force, mass, inverse_mass;
      /** Reference position of each locally relevant dof. */
      std::vector<dealii::Point<3>> support_points;
      /** Vector component (0, 1, 2) of each locally relevant dof. */
      std::vector<unsigned char> dof_component;
      /** Local indices of the x, y, z dofs of each node whose dofs this
       * rank owns (all dofs of a node have the same owner). */
      std::vector<std::array<unsigned int, 3>> node_dofs;
      /** Per condition, the owned dofs it prescribes (only the prescribed
       * components, no hanging nodes). */
      std::vector<TimeIntegration::PrescribedComponents> prescribed;
      /** Per owned dof, 1 if a Dirichlet condition prescribes it. */
      std::vector<std::uint8_t> prescribed_component;
      /** Body force per unit mass per owned dof (empty until the first
       * step or without a body force). */
      std::vector<double> body_acceleration;

      /** A probe point, located once: on its owner the dofs of its cell
       * with the value and real-space gradient of each shape function
       * there (the mesh does not move), so that a sample is a sum over
       * them in the order FEValues would take. */
      struct Probe
      {
        dealii::Point<3>                             point;
        bool                                         owner = false;
        dealii::DoFHandler<3>::active_cell_iterator  cell;
        dealii::Point<3>                             unit_point;
        std::vector<dealii::types::global_dof_index> dofs;
        std::vector<unsigned int>                    component;
        std::vector<double>                          shape_value;
        std::vector<dealii::Tensor<1, 3>>            shape_gradient;
      };
      std::vector<Probe> probes;
      /** The field frames' points and cells (from the first frame on). */
      mutable std::unique_ptr<FieldFrameBuilder> frame_builder;

      VectorType traction_force;
      bool       has_tractions = false;
      /** Part of a coupling: 1 - alpha weights energy and mass. */
      bool           coupled = false;
      WeightFunction weight;
      /** Time of the latest forces, and whether the yield warning was
       * given. */
      double time_of_forces      = 0;
      bool   yield_warning_given = false;
      /** Strain energy of this process's cells with the latest forces
       * (valid while energy_current). */
      double local_strain_energy = 0;
      bool   energy_requested    = false;
      bool   energy_current      = false;
    };
  } // namespace FEM
} // namespace perideal

#endif
