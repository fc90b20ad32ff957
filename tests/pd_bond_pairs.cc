// With the bond stretch, the failure check tests each pair of bonds
// i->j, j->i once, from the node of smaller local index, and marks both;
// with the endpoint average, every directed bond. Both are checked here
// against a test of every directed bond on its own, from the public
// formulas: a lattice under a smooth displacement plus noise (so that
// strains differ from node to node, and a critical value just above the
// median of the criterion values breaks about half the bonds), for the
// endpoint average and for the bond stretch, in Morton and in reverse
// Morton local order, and with a set of protected nodes passed over
// (their bonds stay intact). A node left with too poor a family detaches
// and takes all its bonds. Also: the families, cut by a void, are
// symmetric (what the pairs rely on).

#include <perideal/damage/bond_failure.h>
#include <perideal/geometry/scene.h>
#include <perideal/pd/bond_breaking.h>
#include <perideal/pd/correspondence_model.h>

#include "tests.h"

#include <algorithm>
#include <random>

using namespace dealii;
using namespace perideal;

namespace
{
  void
  check_pairs(const bool with_stretch,
              const bool reverse_order,
              const bool with_protection)
  {
    const std::string name =
      std::string(with_stretch ? "bond stretch" : "endpoint average") +
      (reverse_order ? ", reverse order" : "") +
      (with_protection ? ", protected nodes" : "");
    Geometry::Scene scene;
    // A slot through the thickness: its faces and corners lie on the
    // planes halfway between lattice nodes, where bonds graze them.
    scene.set_box(Point<3>(0, 0, 0),
                  Point<3>(0.009, 0.006, 0.005),
                  {9, 6, 5},
                  {BoundingBox<3>(
                    std::make_pair(Point<3>(0.004, -0.001, -0.001),
                                   Point<3>(0.005, 0.003, 0.006)))});
    Triangulation<3> tria;
    scene.create_triangulation(tria);
    PD::PDParameters              pd;
    Materials::MaterialParameters material;
    PD::CorrespondenceModel       model(PD::create_nodes(tria, reverse_order),
                                  pd,
                                  material,
                                  scene.get_notches());
    model.initialize();
    const PD::NodeSet                     &nodes = model.get_nodes();
    std::mt19937                           random(7);
    std::uniform_real_distribution<double> noise(-2e-6, 2e-6);
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      {
        const Point<3> &X = nodes.reference_position[i];
        Point<3>        y = X;
        y[0] += 0.01 * X[0] * X[0] / 0.009 + noise(random);
        y[1] += 0.003 * X[0] + noise(random);
        y[2] += noise(random);
        model.current_position[i] = y;
        model.displacement[i]     = y - X;
      }
    model.compute_deformation_gradients();
    std::vector<SymmetricTensor<2, 3>> E(nodes.n_owned);
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      E[i] = model.lagrangian_strain(i);

    const PD::BondFamilies &bonds = model.get_bonds();
    auto criterion = [&](const unsigned int i, const unsigned int b) {
      const unsigned int j = bonds.neighbor[b];
      if (!with_stretch)
        return Damage::equivalent_strain(0.5 * (E[i] + E[j]));
      return std::sqrt(Damage::equivalent_strain_squared_with_stretch(
        E[i],
        E[j],
        nodes.reference_position[j] - nodes.reference_position[i],
        model.current_position[j] - model.current_position[i]));
    };
    std::vector<double> values;
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        values.push_back(criterion(i, b));
    // Halfway between the median and the next larger value: no bond sits
    // at the threshold, where the kernel's division-free comparison and
    // the formula here could round apart.
    std::sort(values.begin(), values.end());
    const auto   median = values.begin() + values.size() / 2;
    const double crit =
      0.5 * (*median + *std::upper_bound(median, values.end(), *median));

    ParameterHandler prm;
    perideal_tests::parse_from_string(prm, "");
    perideal_tests::set_parameter(prm,
                                  "Damage/Failure criteria",
                                  "equivalent strain");
    perideal_tests::set_parameter(prm,
                                  "Damage/Bond strain",
                                  with_stretch ?
                                    "endpoint average with bond stretch" :
                                    "endpoint average");
    perideal_tests::set_parameter(prm,
                                  "Damage/Equivalent strain/Critical value",
                                  perideal_tests::to_string(crit));
    Damage::BondFailure failure;
    failure.parse_parameters(prm);
    PD::initialize_critical_values(failure, model, material.bulk_modulus());

    std::vector<std::uint8_t> is_protected(nodes.n_local(), 0);
    if (with_protection)
      for (unsigned int i = 0; i < nodes.n_owned; i += 7)
        is_protected[i] = 1;
    PD::BondBreaking breaking;
    if (with_protection)
      breaking.protect(is_protected, bonds);
    breaking.apply(failure, model, nullptr, false);

    unsigned long n_bonds = 0, n_broken = 0, n_wrong = 0, n_unpaired = 0;
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        {
          const unsigned int j = bonds.neighbor[b];
          // A node whose family became too poor detaches with its bonds.
          const bool broken =
            (criterion(i, b) > crit && !is_protected[i] && !is_protected[j]) ||
            model.detached[i] || model.detached[j];
          ++n_bonds;
          n_broken += broken;
          n_wrong += (bonds.intact[b] == 0) != broken;
          n_unpaired += std::count(bonds.neighbor.begin() + bonds.offset[j],
                                   bonds.neighbor.begin() + bonds.offset[j + 1],
                                   i) != 1;
        }
    perideal_tests::check(n_unpaired == 0,
                          name + ": every bond has its reverse",
                          std::to_string(n_unpaired));
    perideal_tests::check(n_broken > n_bonds / 4 && n_broken < n_bonds * 3 / 4,
                          name + ": a good share of the bonds breaks",
                          std::to_string(n_broken) + " of " +
                            std::to_string(n_bonds));
    perideal_tests::check(n_wrong == 0,
                          name + ": the broken bonds are those of a test of "
                                 "every directed bond",
                          std::to_string(n_wrong) + " of " +
                            std::to_string(n_bonds) + " differ");
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  for (const bool with_stretch : {false, true})
    for (const bool reverse_order : {false, true})
      check_pairs(with_stretch, reverse_order, false);
  check_pairs(true, false, true);
  check_pairs(false, false, true);
}
