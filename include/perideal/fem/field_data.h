#ifndef perideal_fem_field_data_h
#define perideal_fem_field_data_h

#include <perideal/fem/internal_force.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/numerics/data_out.h>

#include <memory>

namespace perideal
{
  namespace FEM
  {
    /**
     * The fields of the finite element side as a DataOut with its patches
     * built: displacement, velocity, Cauchy stress and von Mises stress
     * (from @p law), the subdomain and, in a coupling, alpha = 1 - @p weight
     * at the cell centres. @p u and @p v with ghost values.
     */
    std::unique_ptr<dealii::DataOut<3>>
    build_field_data(const dealii::Mapping<3>    &mapping,
                     const dealii::DoFHandler<3> &dof_handler,
                     const ElasticLaw            &law,
                     const VectorType            &u,
                     const VectorType            &v,
                     const WeightFunction        &weight = WeightFunction());
  } // namespace FEM
} // namespace perideal

#endif
