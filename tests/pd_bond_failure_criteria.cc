// Each failure criterion in a closed-form case: every node of a lattice
// follows the affine stretch F = diag(1 + e, 1, 1), so E = diag(a, 0, 0)
// with a = e + e^2/2 at every node and E_b = E for every bond. Closed
// forms: equivalent strain sqrt(2/3) |dev E| = 2a/3; volumetric strain
// I1 + I2 + I3 = a; bond stretch |F n| - 1 = sqrt((1+e)^2 n_x^2 + n_y^2 +
// n_z^2) - 1, largest (= e) for bonds along x. Just below the critical
// value no bond breaks; just above, every bond breaks (strain criteria) or
// exactly the bonds along x (stretch). The volumetric strain again under
// the isotropic stretch F = (1 + e) I, where I2 and I3 of E = a I count:
// I1 + I2 + I3 = (1 + a)^3 - 1.
//
// "Bond strain = endpoint average with bond stretch": for the affine
// stretch E_b = E, so the same thresholds hold. Its own closed form: the
// nodes x >= 3 mm are moved rigidly by g along x while every node keeps
// F = I (as nodes do on both faces of an opened crack). Then E_b =
// s n (x) n with the bond's Green strain s = (2 g xi_x + g^2) / (2 |xi|^2),
// and E_eq(E_b) = 2|s|/3; the largest s is that of the shortest bonds
// across the cut, xi = h e_x: s = g/h + g^2/(2 h^2). At E_eq = crit (1 +-
// 1e-6) none of them, or exactly those (one per lattice column), break.

#include <perideal/damage/bond_failure.h>
#include <perideal/geometry/scene.h>
#include <perideal/pd/bond_breaking.h>
#include <perideal/pd/correspondence_model.h>

#include "tests.h"

#include <random>

using namespace dealii;
using namespace perideal;

namespace
{
  /** Number of bonds (directed) broken by one check at stretch e. */
  unsigned long
  broken_at(const std::string &criterion,
            const double       crit,
            const double       e,
            unsigned long     &n_axial,
            const bool         with_stretch = false,
            const double       gap          = 0,
            const bool         isotropic    = false)
  {
    ParameterHandler prm;
    perideal_tests::parse_from_string(prm, "");
    perideal_tests::set_parameter(prm, "Damage/Failure criteria", criterion);
    if (with_stretch)
      perideal_tests::set_parameter(prm,
                                    "Damage/Bond strain",
                                    "endpoint average with bond stretch");
    const std::string sub =
      criterion == "equivalent strain" ? "Equivalent strain" :
      criterion == "volumetric strain" ? "Volumetric strain" :
                                         "Critical stretch";
    perideal_tests::set_parameter(prm,
                                  "Damage/" + sub + "/Critical value",
                                  perideal_tests::to_string(crit));
    Damage::BondFailure failure;
    failure.parse_parameters(prm);

    Geometry::Scene scene;
    scene.set_box(Point<3>(0, 0, 0), Point<3>(0.006, 0.005, 0.004), {6, 5, 4});
    Triangulation<3> tria;
    scene.create_triangulation(tria);
    PD::PDParameters              pd;
    Materials::MaterialParameters material;
    PD::CorrespondenceModel       model(PD::create_nodes(tria), pd, material);
    model.initialize();
    PD::initialize_critical_values(failure, model, material.bulk_modulus());
    const PD::NodeSet &nodes = model.get_nodes();
    n_axial                  = 0;
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      {
        Point<3> y = nodes.reference_position[i];
        for (unsigned int d = 0; d < (isotropic ? 3 : 1); ++d)
          y[d] *= 1 + e;
        if (gap > 0 && y[0] >= 0.003 - 1e-12)
          y[0] += gap;
        model.current_position[i] = y;
        model.displacement[i]     = y - nodes.reference_position[i];
        const auto &b             = model.get_bonds();
        for (unsigned int k = b.offset[i]; k < b.offset[i + 1]; ++k)
          {
            const Tensor<1, 3> xi = nodes.reference_position[b.neighbor[k]] -
                                    nodes.reference_position[i];
            n_axial += (std::abs(xi[1]) + std::abs(xi[2]) < 1e-12);
          }
      }
    model.compute_deformation_gradients();
    if (gap > 0)
      for (auto &H : model.displacement_gradient)
        H = Tensor<2, 3>();
    PD::BondBreaking().apply(failure, model);
    unsigned long broken = 0;
    for (const auto mu : model.get_bonds().intact)
      broken += (mu == 0);
    return broken;
  }
} // namespace

int
main()
{
  perideal_tests::initlog();
  unsigned long n_axial;
  // Stretch e along x with Green strain a: (1 + e)^2 = 1 + 2a.
  auto e_for = [](const double a) { return std::sqrt(1 + 2 * a) - 1; };

  // Equivalent strain 2a/3 = crit  <=>  a = 1.5 crit.
  {
    const double        crit = 0.0042, a = 1.5 * crit;
    const unsigned long below =
      broken_at("equivalent strain", crit, e_for(a * (1 - 1e-6)), n_axial);
    const unsigned long above =
      broken_at("equivalent strain", crit, e_for(a * (1 + 1e-6)), n_axial);
    perideal_tests::check(below == 0,
                          "equivalent strain: none broken just below",
                          std::to_string(below));
    perideal_tests::check(above > 0 && above % 2 == 0,
                          "equivalent strain: bonds break just above");
    const unsigned long below_s = broken_at(
      "equivalent strain", crit, e_for(a * (1 - 1e-6)), n_axial, true);
    const unsigned long above_s = broken_at(
      "equivalent strain", crit, e_for(a * (1 + 1e-6)), n_axial, true);
    perideal_tests::check(below_s == 0 && above_s == above,
                          "equivalent strain with bond stretch, affine: "
                          "the same thresholds",
                          std::to_string(below_s) + ", " +
                            std::to_string(above_s));
  }
  // Bond stretch across a rigid cut: 2 s / 3 = crit with s = g/h + g^2/2h^2.
  {
    const double crit = 0.0042, h = 0.001;
    auto g_for = [&](const double s) { return h * (std::sqrt(1 + 2 * s) - 1); };
    const unsigned long below = broken_at("equivalent strain",
                                          crit,
                                          0,
                                          n_axial,
                                          true,
                                          g_for(1.5 * crit * (1 - 1e-6)));
    const unsigned long above = broken_at("equivalent strain",
                                          crit,
                                          0,
                                          n_axial,
                                          true,
                                          g_for(1.5 * crit * (1 + 1e-6)));
    const unsigned long plain = broken_at(
      "equivalent strain", crit, 0, n_axial, false, g_for(100 * crit));
    std::cout << "bond stretch across a cut: " << above
              << " directed bonds broken just above" << std::endl;
    perideal_tests::check(below == 0,
                          "bond stretch across a cut: none broken just below",
                          std::to_string(below));
    perideal_tests::check(above == 2 * 5 * 4,
                          "bond stretch across a cut: exactly the 20 shortest "
                          "bonds across it break just above",
                          std::to_string(above));
    perideal_tests::check(plain == 0,
                          "endpoint average: no bond across the cut breaks "
                          "even at s = 100 crit",
                          std::to_string(plain));
  }
  // The closed form of E_eq(E_b)^2 used in the failure loop against forming
  // E_b; and E_b = E for affine motion Y = F xi.
  {
    std::mt19937                           rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    double                                 err_closed = 0, err_affine = 0;
    for (unsigned int n = 0; n < 1000; ++n)
      {
        SymmetricTensor<2, 3> Ei, Ej;
        Tensor<2, 3>          F = unit_symmetric_tensor<3>();
        Tensor<1, 3>          xi, Y;
        for (unsigned int a = 0; a < 3; ++a)
          {
            xi[a] = u(rng);
            Y[a]  = xi[a] + 0.01 * u(rng);
            for (unsigned int c = 0; c < 3; ++c)
              {
                Ei[a][c] = 0.01 * u(rng);
                Ej[a][c] = 0.01 * u(rng);
                F[a][c] += 0.01 * u(rng);
              }
          }
        const double direct = Damage::equivalent_strain(
          Damage::bond_strain_with_stretch(0.5 * (Ei + Ej), xi, Y));
        err_closed =
          std::max(err_closed,
                   std::abs(
                     std::sqrt(Damage::equivalent_strain_squared_with_stretch(
                       Ei, Ej, xi, Y)) -
                     direct) /
                     direct);
        const SymmetricTensor<2, 3> E =
          0.5 * (symmetrize(transpose(F) * F) - unit_symmetric_tensor<3>());
        err_affine = std::max(
          err_affine,
          (Damage::bond_strain_with_stretch(E, xi, F * xi) - E).norm() /
            E.norm());
      }
    std::cout << "closed form of E_eq(E_b): relative error " << err_closed
              << "; affine E_b - E: " << err_affine << std::endl;
    perideal_tests::check(err_closed < 1e-10,
                          "closed form of E_eq(E_b) equals forming E_b");
    perideal_tests::check(err_affine < 1e-12,
                          "affine motion: E_b with bond stretch equals E");
  }
  // Volumetric strain I1 + I2 + I3 = a.
  {
    const double        crit = 0.003;
    const unsigned long below =
      broken_at("volumetric strain", crit, e_for(crit * (1 - 1e-6)), n_axial);
    const unsigned long above =
      broken_at("volumetric strain", crit, e_for(crit * (1 + 1e-6)), n_axial);
    perideal_tests::check(below == 0,
                          "volumetric strain: none broken just below",
                          std::to_string(below));
    perideal_tests::check(above > 0,
                          "volumetric strain: bonds break just above");
  }
  // Volumetric strain of the isotropic stretch F = (1 + e) I, E = a I:
  // I1 + I2 + I3 = 3a + 3a^2 + a^3 = (1 + a)^3 - 1, where I2 and I3 count
  // (a 10% error in I2 moves the threshold by 1e-3 of crit).
  {
    const double        crit = 0.03, a = std::cbrt(1 + crit) - 1;
    const unsigned long below = broken_at("volumetric strain",
                                          crit,
                                          e_for(a * (1 - 1e-6)),
                                          n_axial,
                                          false,
                                          0,
                                          true);
    const unsigned long above = broken_at("volumetric strain",
                                          crit,
                                          e_for(a * (1 + 1e-6)),
                                          n_axial,
                                          false,
                                          0,
                                          true);
    perideal_tests::check(below == 0,
                          "volumetric strain, isotropic: none broken just "
                          "below",
                          std::to_string(below));
    perideal_tests::check(above > 0,
                          "volumetric strain, isotropic: bonds break just "
                          "above");
  }
  // Critical stretch: only the bonds along x exceed s_c at e = s_c (1 + 1e-6).
  {
    const double        crit = 0.002;
    const unsigned long below =
      broken_at("critical stretch", crit, crit * (1 - 1e-6), n_axial);
    const unsigned long above =
      broken_at("critical stretch", crit, crit * (1 + 1e-6), n_axial);
    std::cout << "critical stretch: " << above << " broken, " << n_axial
              << " along x" << std::endl;
    perideal_tests::check(below == 0,
                          "critical stretch: none broken just below",
                          std::to_string(below));
    perideal_tests::check(
      above == n_axial && n_axial > 0,
      "critical stretch: exactly the bonds along x break just above",
      std::to_string(above) + " vs " + std::to_string(n_axial));
  }
}
