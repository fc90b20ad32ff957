// Each failure criterion in a closed-form case: every node of a lattice
// follows the affine stretch F = diag(1 + e, 1, 1), so E = diag(a, 0, 0)
// with a = e + e^2/2 at every node and E_b = E for every bond. Closed
// forms: equivalent strain sqrt(2/3) |dev E| = 2a/3; volumetric strain
// I1 + I2 + I3 = a; bond stretch |F n| - 1 = sqrt((1+e)^2 n_x^2 + n_y^2 +
// n_z^2) - 1, largest (= e) for bonds along x. Just below the critical
// value no bond breaks; just above, every bond breaks (strain criteria) or
// exactly the bonds along x (stretch).

#include <perideal/damage/bond_failure.h>
#include <perideal/geometry/scene.h>
#include <perideal/pd/correspondence_model.h>

#include "tests.h"

using namespace dealii;
using namespace perideal;

namespace
{
  /** Number of bonds (directed) broken by one check at stretch e. */
  unsigned long
  broken_at(const std::string &criterion,
            const double       crit,
            const double       e,
            unsigned long     &n_axial)
  {
    ParameterHandler prm;
    perideal_tests::parse_from_string(prm, "");
    perideal_tests::set_parameter(prm, "Damage/Failure criteria", criterion);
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
    failure.initialize(model, material.bulk_modulus());
    const PD::NodeSet &nodes = model.get_nodes();
    n_axial                  = 0;
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      {
        Point<3> y = nodes.reference_position[i];
        y[0] *= 1 + e;
        model.current_position[i] = y;
        const auto &b             = model.get_bonds();
        for (unsigned int k = b.offset[i]; k < b.offset[i + 1]; ++k)
          {
            const Tensor<1, 3> xi = nodes.reference_position[b.neighbor[k]] -
                                    nodes.reference_position[i];
            n_axial += (std::abs(xi[1]) + std::abs(xi[2]) < 1e-12);
          }
      }
    model.compute_deformation_gradients();
    failure.break_bonds(model);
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

  // Equivalent strain 2a/3 = crit  <=>  a = 1.5 crit.
  {
    const double crit = 0.0042, a = 1.5 * crit;
    auto e_for = [](const double a) { return std::sqrt(1 + 2 * a) - 1; };
    const unsigned long below =
      broken_at("equivalent strain", crit, e_for(a * (1 - 1e-6)), n_axial);
    const unsigned long above =
      broken_at("equivalent strain", crit, e_for(a * (1 + 1e-6)), n_axial);
    perideal_tests::check(below == 0,
                          "equivalent strain: none broken just below",
                          std::to_string(below));
    perideal_tests::check(above > 0 && above % 2 == 0,
                          "equivalent strain: bonds break just above");
  }
  // Volumetric strain I1 + I2 + I3 = a.
  {
    const double crit = 0.003;
    auto e_for        = [](const double a) { return std::sqrt(1 + 2 * a) - 1; };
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
