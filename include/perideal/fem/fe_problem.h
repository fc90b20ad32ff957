#ifndef perideal_fem_fe_problem_h
#define perideal_fem_fe_problem_h

#include <perideal/fem/fe_output.h>
#include <perideal/fem/fe_parameters.h>
#include <perideal/fem/internal_force.h>
#include <perideal/geometry/boundary_conditions.h>
#include <perideal/geometry/scene.h>
#include <perideal/io/result_tables.h>
#include <perideal/io/run_parameters.h>
#include <perideal/materials/material_parameters.h>
#include <perideal/time_integration/explicit_problem.h>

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
     * Explicit elastodynamics with deal.II finite elements on a
     * parallel::distributed::Triangulation: FESystem(FE_Q(p), 3), lumped
     * mass, internal forces by a cell loop, the same modified central
     * difference as the peridynamic side, Dirichlet conditions from the
     * shared "Boundary condition N" subsections (by region or boundary id),
     * tractions, probes, statistics and DataOut fields. Each MPI rank owns
     * the degrees of freedom of its cells; the results do not depend on
     * the number of ranks (up to round-off in the order of summation).
     */
    class FiniteElementProblem : public TimeIntegration::ExplicitProblem
    {
    public:
      /** Declare the subsections only this problem reads. */
      static void
      declare_parameters(dealii::ParameterHandler &prm);

      /** Read the parameters, build mesh, dofs, constraints, mass and the
       * boundary/probe sets. All input errors are raised here. */
      FiniteElementProblem(dealii::ParameterHandler &prm,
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

      /** Probe samples at the points of "Probes" (collective; valid on
       * every rank). */
      std::vector<IO::ProbeSample>
      probe_samples() const;

      /** Kinetic energy at the current step, 1/2 v^{n-1/2} M v^{n+1/2}
       * (collective): with the strain energy it is the quantity the central
       * difference conserves exactly for a linear undamped body. */
      double
      kinetic_energy(const double dt) const;
      /** Strain energy (collective). */
      double
      strain_energy() const;
      /** Work of tractions, body forces and reactions so far
       * (collective). */
      double
      external_work() const;

      /** The smallest-element estimate h_min / (c_d k(p)) [s]. */
      double
      element_time_step() const;

    private:
      void
      make_mesh(dealii::ParameterHandler &prm);
      void
      setup_boundary_conditions();
      void
      setup_probes(const std::vector<dealii::Point<3>> &points);
      void
      apply_boundary_conditions(const double t, const double dt);
      /** Internal plus traction forces at the current state and time t. */
      void
      compute_forces(const double t);
      void
      add_tractions(const double t);

      MPI_Comm                                        comm;
      const IO::RunParameters                        &run;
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
      std::unique_ptr<InternalForce>    internal_force;
      double                            h_min = 0;

      VectorType displacement, velocity, force, mass, inverse_mass;
      /** Reference position of each locally relevant dof. */
      std::vector<dealii::Point<3>> support_points;
      /** Vector component (0, 1, 2) of each locally relevant dof. */
      std::vector<unsigned char> dof_component;
      /** Local indices of the x, y, z dofs of each node whose dofs this
       * rank owns (all dofs of a node have the same owner). */
      std::vector<std::array<unsigned int, 3>> node_dofs;
      /** Per condition, the local indices of the owned dofs it prescribes
       * (only the prescribed components, no hanging nodes). */
      std::vector<std::vector<unsigned int>> bc_dofs;
      /** Per owned dof, whether a Dirichlet condition prescribes it. */
      std::vector<bool> prescribed;

      struct Probe
      {
        dealii::Point<3>                            point;
        bool                                        owner = false;
        dealii::DoFHandler<3>::active_cell_iterator cell;
        dealii::Point<3>                            unit_point;
      };
      std::vector<Probe> probes;

      double     work_external   = 0;
      double     next_field_time = 0;
      double     max_speed       = 0;
      double     last_dt         = 0;
      VectorType traction_force;
      bool       has_tractions = false;

      IO::ProbeTable               probe_table;
      IO::StatisticsTable          statistics;
      std::unique_ptr<FieldOutput> field_output;
    };
  } // namespace FEM
} // namespace perideal

#endif
