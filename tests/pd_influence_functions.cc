// The bond weights mu w(|xi|) V_j of every influence function in the bond
// sums. With the constant function the model reads the weight from the
// bond status and the node volume; with the others it stores it per bond.
// For each function, on a 12 x 6 x 6 lattice with free surfaces, a
// non-affine motion and some bonds broken, the test sums with its own w(r)
// (Peridynamics/Influence function: 1, 1 - r/delta, delta/r,
// exp(-(2r/delta)^2)) and the node volumes, and compares node by node:
//  - the shape tensor K = sum w V xi (x) xi (the inverse of the model's K^-1),
//  - F = (sum w V Y (x) xi) K^-1,
//  - the force density sum w V (B_i + B_j) xi (no stabilisation, so that
//    B, the model's, is the whole force state),
//  - the damage 1 - sum_intact w V / sum_all w V,
// each to 1e-12 of its node's largest entry. Reading the weights of one
// function where another's belong fails
// them by far more (checked by mutation).

#include <perideal/pd/pd_region.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <random>

using namespace dealii;
using namespace perideal;

namespace
{
  double
  influence(const std::string &name, const double r, const double delta)
  {
    if (name == "conical")
      return 1. - r / delta;
    if (name == "inverse distance")
      return delta / r;
    if (name == "gaussian")
      return std::exp(-4. * r * r / (delta * delta));
    return 1.;
  }

  double
  largest_entry(const Tensor<2, 3> &T)
  {
    double m = 0;
    for (unsigned int a = 0; a < 3; ++a)
      for (unsigned int b = 0; b < 3; ++b)
        m = std::max(m, std::abs(T[a][b]));
    return m;
  }

  void
  check_function(const std::string &name)
  {
    ParameterHandler prm;
    perideal_tests::parse_from_string(prm, R"(
      subsection Geometry
        set Box lower corner = -0.006, -0.003, -0.003
        set Box upper corner = 0.006, 0.003, 0.003
        set Subdivisions = 12, 6, 6
      end
      subsection Peridynamics
        set Stabilization coefficient = 0
      end
      subsection Output
        set Directory = out
        set Field formats = none
      end)");
    perideal_tests::set_parameter(prm, "Peridynamics/Influence function", name);
    perideal_tests::QuietProblem quiet_problem(prm);
    auto                        &model = quiet_problem.problem->get_model();
    const PD::NodeSet           &nodes = model.get_nodes();
    auto                        &bonds = model.get_bonds();
    const unsigned int           n     = nodes.n_owned;
    const auto                  &X     = nodes.reference_position;
    const double                 delta = model.get_horizon();
    const auto w = [&](const unsigned int i, const unsigned int b) {
      const unsigned int j = bonds.neighbor[b];
      return bonds.intact[b] ?
               influence(name, X[i].distance(X[j]), delta) * nodes.volume[j] :
               0.;
    };

    // A non-affine motion and velocity, then every seventh bond of the
    // first half of the nodes broken (with its reverse).
    std::mt19937                           random(11);
    std::uniform_real_distribution<double> noise(-1., 1.);
    for (unsigned int i = 0; i < nodes.n_local(); ++i)
      for (unsigned int d = 0; d < 3; ++d)
        {
          model.current_position[i][d] =
            X[i][d] * (1 + 1e-3 * d) + 1e-2 * nodes.spacing * noise(random);
          model.velocity[i][d] = noise(random);
        }
    for (unsigned int i = 0; i < nodes.n_local(); ++i)
      model.displacement[i] = model.current_position[i] - X[i];
    std::vector<std::uint8_t> changed(n, 0);
    for (unsigned int i = 0; i < n / 2; ++i)
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        if ((b % 7) == 0 && bonds.neighbor[b] < n && bonds.intact[b])
          {
            changed[i] = changed[bonds.neighbor[b]] = 1;
            bonds.break_bond(i, b, n);
          }
    std::vector<unsigned int> queue;
    for (unsigned int i = 0; i < n; ++i)
      if (changed[i])
        queue.push_back(i);
    model.update_after_bond_breaking(queue);
    model.compute_deformation_gradients(true);
    model.update_stresses(1e-9);
    model.compute_force_densities();
    const auto &Bt = model.get_force_operators();

    double worst_K = 0, worst_F = 0, worst_f = 0, worst_damage = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        Tensor<2, 3> K, N;
        Tensor<1, 3> f;
        double       intact = 0, all = 0;
        for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
          {
            const unsigned int j  = bonds.neighbor[b];
            const Tensor<1, 3> xi = X[j] - X[i];
            const Tensor<1, 3> Y =
              model.current_position[j] - model.current_position[i];
            const double wb = w(i, b);
            K += wb * outer_product(xi, xi);
            N += wb * outer_product(Y, xi);
            f += wb * (transpose(Bt[i]) + transpose(Bt[j])) * xi;
            intact += wb;
            all += influence(name, xi.norm(), delta) * nodes.volume[j];
          }
        const Tensor<2, 3> K_model = invert(model.shape_tensor_inverse[i]);
        worst_K =
          std::max(worst_K, largest_entry(K_model - K) / largest_entry(K));
        const Tensor<2, 3> F = N * invert(K);
        worst_F              = std::max(worst_F,
                           largest_entry(model.deformation_gradient(i) - F) /
                             largest_entry(F));
        double f_scale       = 0;
        for (unsigned int d = 0; d < 3; ++d)
          f_scale = std::max(f_scale, std::abs(f[d]));
        worst_f =
          std::max(worst_f, (model.force_density[i] - f).norm() / f_scale);
        worst_damage =
          std::max(worst_damage,
                   std::abs(model.damage(i) - (1. - intact / all)));
      }
    perideal_tests::check(worst_K < 1e-12,
                          name + ": the shape tensors",
                          std::to_string(worst_K));
    perideal_tests::check(worst_F < 1e-12,
                          name + ": the deformation gradients",
                          std::to_string(worst_F));
    perideal_tests::check(worst_f < 1e-12,
                          name + ": the force densities",
                          std::to_string(worst_f));
    perideal_tests::check(worst_damage < 1e-12,
                          name + ": the damage",
                          std::to_string(worst_damage));
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  for (const std::string name :
       {"constant", "conical", "inverse distance", "gaussian"})
    check_function(name);
}
