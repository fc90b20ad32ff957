#ifndef perideal_app_setup_checks_h
#define perideal_app_setup_checks_h

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <ostream>
#include <string>

namespace perideal
{
  namespace App
  {
    /**
     * The checks of a scene that need no mesh or node list, run before the
     * regions are built: the memory estimate (printed as a header line on
     * rank 0 to @p out, and an error if the scene cannot fit, see
     * check_memory()), and the initial conditions, body force, boundary
     * conditions and tractions evaluated at nodes and vertices of the body
     * over [0, End time] (finite and within Geometry::ValueBounds). Every
     * process reaches the same verdict; errors are InputErrors naming the
     * parameter.
     */
    void
    check_scene_at_setup(dealii::ParameterHandler &prm,
                         const MPI_Comm            comm,
                         std::ostream             &out);

    /** An InputError naming Output/Directory on every process if rank 0
     * could not create @p directory (nothing is created here: only a fully
     * checked input gets an output directory). */
    void
    check_output_directory(const std::string &directory, const MPI_Comm comm);
  } // namespace App
} // namespace perideal

#endif
