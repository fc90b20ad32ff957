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
     * Add the lumped masses @p cell_mass of the dofs @p dofs (a cell's) to
     * @p mass: a free dof's to itself, a constrained dof's to its masters
     * in the shares |c_j| / sum_k |c_k| of its coefficients c_j (nothing
     * for a constraint without masters). For Q1 hanging nodes the
     * coefficients are positive and sum to one: this is then the row sum
     * of the condensed mass C^T M C, bit for bit what deal.II's
     * distribute_local_to_global() gives. From Q2 on some are negative
     * (-1/8 at an edge's quarter point), and the row sum takes mass away
     * from a master: in a coupling's overlap, where the finite elements'
     * weight falls to zero, masters' masses came out negative. The
     * absolute shares keep every mass positive and the total the same.
     */
    void
    add_lumped_masses(const dealii::AffineConstraints<double> &constraints,
                      const dealii::Vector<double>            &cell_mass,
                      const std::vector<dealii::types::global_dof_index> &dofs,
                      VectorType                                         &mass);

    /**
     * The diagonal (lumped) mass of every degree of freedom, m_i =
     * sum_q rho phi_i(x_q) JxW_q, condensed onto the unconstrained degrees
     * of freedom by @p constraints with add_lumped_masses() (constrained
     * entries are zero).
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
