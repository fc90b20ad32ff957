// The lumped masses of the unconstrained degrees of freedom must be
// positive (check_positive_masses). Expected from the definition:
// - the masses of a valid mesh with hanging nodes pass (constrained dofs
//   have zero mass after condensation and are exempt);
// - a zero or a negative entry of an unconstrained dof gives an InputError
//   that names the parameter, the dof and the cell it belongs to;
// - a zero entry of a constrained (hanging-node) dof passes.

#include <perideal/base/input_error.h>
#include <perideal/fem/lumped_mass.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_generator.h>

#include "tests.h"

using namespace dealii;
using namespace perideal;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();

  parallel::distributed::Triangulation<3> tria(MPI_COMM_WORLD);
  GridGenerator::subdivided_hyper_rectangle(tria,
                                            {2, 1, 1},
                                            Point<3>(0, 0, 0),
                                            Point<3>(0.2, 0.1, 0.1));
  tria.begin_active()->set_refine_flag();
  tria.execute_coarsening_and_refinement();
  const FESystem<3> fe(FE_Q<3>(QGaussLobatto<1>(2)), 3);
  DoFHandler<3>     dof_handler(tria);
  dof_handler.distribute_dofs(fe);
  IndexSet relevant;
  DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);
  AffineConstraints<double> constraints(relevant);
  DoFTools::make_hanging_node_constraints(dof_handler, constraints);
  constraints.close();
  const MappingQ<3> mapping(1);

  FEM::VectorType mass(dof_handler.locally_owned_dofs(),
                       relevant,
                       MPI_COMM_WORLD);
  FEM::compute_lumped_mass(mapping, dof_handler, constraints, 2710, mass);
  std::vector<std::uint8_t> constrained(mass.locally_owned_size());
  unsigned int              first_free = 0, first_constrained = 0;
  for (unsigned int l = 0; l < constrained.size(); ++l)
    {
      constrained[l] =
        constraints.is_constrained(mass.get_partitioner()->local_to_global(l));
      if (constrained[l] && !first_constrained)
        first_constrained = l;
    }
  while (constrained[first_free])
    ++first_free;
  perideal_tests::check(first_constrained > 0, "the mesh has hanging nodes");

  auto error_of = [&](const FEM::VectorType &m) -> std::string {
    try
      {
        FEM::check_positive_masses(m, constrained, dof_handler, MPI_COMM_WORLD);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  };

  perideal_tests::check(error_of(mass).empty(),
                        "positive masses of a valid mesh pass");
  for (const double bad : {0., -1e-3})
    {
      FEM::VectorType m(mass);
      m.local_element(first_free) = bad;
      const std::string e         = error_of(m);
      const std::string dof =
        "degree of freedom " +
        std::to_string(mass.get_partitioner()->local_to_global(first_free));
      perideal_tests::check(e.find("Geometry/Mesh file") != std::string::npos &&
                              e.find(dof) != std::string::npos &&
                              e.find("cell ") != std::string::npos &&
                              e.find("must be positive") != std::string::npos,
                            "mass " + perideal_tests::to_string(bad) +
                              " of a free dof: error naming the dof and cell",
                            e);
    }
  {
    FEM::VectorType m(mass);
    m.local_element(first_constrained) = 0;
    perideal_tests::check(error_of(m).empty(),
                          "zero mass of a constrained dof passes");
  }
}
