#ifndef perideal_fem_lumped_mass_h
#define perideal_fem_lumped_mass_h

#include <perideal/fem/internal_force.h>

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>

#include <cstdint>
#include <vector>

namespace perideal
{
  namespace FEM
  {
    /**
     * The diagonal (lumped) mass of every degree of freedom, m_i =
     * sum_q rho phi_i(x_q) JxW_q, condensed onto the unconstrained degrees
     * of freedom by @p constraints (constrained entries are zero).
     *
     * For p = 1 the quadrature is QGauss(2): m_i is then the row sum of the
     * consistent mass matrix (every row sum is positive for Q1). For
     * p >= 2 row sums of Q_p can vanish or turn negative at the vertices,
     * so the rule is QGaussLobatto(p + 1), whose points are the nodes of
     * FE_Q(p): the nodal-quadrature mass matrix is diagonal and positive.
     * Either way each component's masses sum to the body's mass, since the
     * shape functions of a component sum to one.
     *
     * @p mass must have the ghost layout of the region's vectors; it is
     * compressed on return.
     */
    void
    compute_lumped_mass(const dealii::Mapping<3>                &mapping,
                        const dealii::DoFHandler<3>             &dof_handler,
                        const dealii::AffineConstraints<double> &constraints,
                        const double                             density,
                        VectorType                              &mass,
                        const WeightFunction &weight = WeightFunction());

    /**
     * Throw an InputError naming the dof and its cell if a lumped mass of
     * an unconstrained dof (@p constrained[l] = 0) is not positive
     * (collective).
     */
    void
    check_positive_masses(const VectorType                &mass,
                          const std::vector<std::uint8_t> &constrained,
                          const dealii::DoFHandler<3>     &dof_handler,
                          const MPI_Comm                   comm);
  } // namespace FEM
} // namespace perideal

#endif
