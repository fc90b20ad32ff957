#ifndef perideal_tests_fem_test_mesh_h
#define perideal_tests_fem_test_mesh_h

// The set-up shared by the finite element unit tests: aluminium's
// constants, and a distributed box mesh (made and refined by the test)
// with an FE_Q(p)^3 element on Gauss-Lobatto points, its dofs and the
// hanging-node constraints.

#include <perideal/fem/force_kernel.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/lac/affine_constraints.h>

#include <functional>
#include <memory>
#include <vector>

namespace perideal_tests
{
  const double rho = 2710, E = 69e9, nu = 0.33;
  const double lambda = E * nu / ((1 + nu) * (1 - 2 * nu));
  const double mu     = E / (2 * (1 + nu));

  struct FeTestMesh
  {
    dealii::parallel::distributed::Triangulation<3> tria;
    std::unique_ptr<dealii::FESystem<3>>            fe;
    dealii::DoFHandler<3>                           dof_handler;
    dealii::MappingQ<3>                             mapping;
    dealii::AffineConstraints<double>               constraints;
    dealii::IndexSet                                owned, relevant;

    /** @p make_mesh creates (and refines) the mesh in the empty
     * triangulation; then the Q_p element's dofs and constraints. */
    FeTestMesh(const unsigned int                                     p,
               const std::function<void(
                 dealii::parallel::distributed::Triangulation<3> &)> &make_mesh)
      : tria(MPI_COMM_WORLD)
      , dof_handler(tria)
      , mapping(1)
    {
      make_mesh(tria);
      fe = std::make_unique<dealii::FESystem<3>>(
        dealii::FE_Q<3>(dealii::QGaussLobatto<1>(p + 1)), 3);
      dof_handler.distribute_dofs(*fe);
      owned = dof_handler.locally_owned_dofs();
      dealii::DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
      constraints.reinit(relevant);
      dealii::DoFTools::make_hanging_node_constraints(dof_handler, constraints);
      constraints.close();
    }

    void
    reinit(perideal::FEM::VectorType &v) const
    {
      v.reinit(owned, relevant, MPI_COMM_WORLD);
    }

    /** The nodal interpolation of @p f (component by component) into
     * @p u (already laid out), made to satisfy the constraints, with ghost
     * values. */
    void
    interpolate(
      const std::function<dealii::Tensor<1, 3>(const dealii::Point<3> &)> &f,
      perideal::FEM::VectorType &u) const
    {
      std::vector<dealii::types::global_dof_index> dofs(fe->n_dofs_per_cell());
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              if (owned.is_element(dofs[i]))
                {
                  const dealii::Point<3> X =
                    mapping.transform_unit_to_real_cell(
                      cell, fe->unit_support_point(i));
                  u(dofs[i]) = f(X)[fe->system_to_component_index(i).first];
                }
          }
      constraints.distribute(u);
      u.update_ghost_values();
    }
  };

  /** Refine once the owned cells of @p tria whose centre @p inside
   * accepts. */
  inline void
  refine_where(dealii::parallel::distributed::Triangulation<3>     &tria,
               const std::function<bool(const dealii::Point<3> &)> &inside)
  {
    for (const auto &cell : tria.active_cell_iterators())
      if (cell->is_locally_owned() && inside(cell->center()))
        cell->set_refine_flag();
    tria.execute_coarsening_and_refinement();
  }
} // namespace perideal_tests

#endif
