// Per-bond critical values: the value of a bond depends only on the seed
// and the two global node identities, so two node orderings (Morton and
// reversed) give identical values bond by bond, both directions of a bond
// agree, and the sample statistics of the undirected bonds match the
// requested distribution within sampling error (4 standard errors):
// normal (mean m, standard deviation m cov; truncation far in the tail),
// Weibull (mean s Gamma(1 + 1/k), variance s^2 (Gamma(1 + 2/k) -
// Gamma(1 + 1/k)^2)).

#include <perideal/damage/bond_failure.h>
#include <perideal/geometry/scene.h>
#include <perideal/pd/bond_breaking.h>
#include <perideal/pd/correspondence_model.h>

#include "tests.h"

#include <map>

using namespace dealii;
using namespace perideal;

namespace
{
  std::map<std::pair<std::uint64_t, std::uint64_t>, double>
  draw(const std::string &distribution, const bool reverse, bool &symmetric)
  {
    ParameterHandler prm;
    perideal_tests::parse_from_string(prm, R"(
      subsection Damage
        set Failure criteria = equivalent strain
        set Seed = 2024
        subsection Equivalent strain
          set Critical value = 0.01
          set Coefficient of variation = 0.1
          set Weibull modulus = 8
        end
      end)");
    perideal_tests::set_parameter(prm,
                                  "Damage/Equivalent strain/Distribution",
                                  distribution);
    Damage::BondFailure failure;
    failure.parse_parameters(prm);
    Geometry::Scene scene;
    scene.set_box(Point<3>(0, 0, 0),
                  Point<3>(0.012, 0.010, 0.008),
                  {12, 10, 8});
    Triangulation<3> tria;
    scene.create_triangulation(tria);
    PD::PDParameters              pd;
    Materials::MaterialParameters material;
    PD::CorrespondenceModel       model(PD::create_nodes(tria, reverse),
                                  pd,
                                  material);
    PD::initialize_critical_values(failure, model, material.bulk_modulus());
    const auto &bonds = model.get_bonds();
    const auto  values =
      failure.critical_values("equivalent strain", bonds.n_bonds());
    const auto &gid = model.get_nodes().global_id;
    std::map<std::pair<std::uint64_t, std::uint64_t>, double> by_bond;
    symmetric = true;
    for (unsigned int i = 0; i < model.get_nodes().n_owned; ++i)
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        {
          const auto key       = std::make_pair(gid[i], gid[bonds.neighbor[b]]);
          by_bond[key]         = values[b];
          const unsigned int j = bonds.neighbor[b];
          for (unsigned int r = bonds.offset[j]; r < bonds.offset[j + 1]; ++r)
            if (bonds.neighbor[r] == i)
              symmetric &= (values[b] == values[r]);
        }
    return by_bond;
  }
} // namespace

int
main()
{
  perideal_tests::initlog();
  for (const std::string distribution : {"normal", "weibull"})
    {
      bool       sym_a, sym_b;
      const auto a = draw(distribution, false, sym_a);
      const auto b = draw(distribution, true, sym_b);
      perideal_tests::check(a == b,
                            distribution +
                              ": identical for two node orderings");
      perideal_tests::check(sym_a && sym_b,
                            distribution + ": both directions of a bond agree");

      double        sum = 0, sum2 = 0;
      unsigned long n = 0;
      for (const auto &entry : a)
        if (entry.first.first < entry.first.second)
          {
            sum += entry.second;
            sum2 += entry.second * entry.second;
            ++n;
          }
      const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
      double       m, s;
      if (distribution == "normal")
        {
          m = 0.01;
          s = 0.001;
        }
      else
        {
          const double k = 8, g1 = std::tgamma(1 + 1 / k),
                       g2 = std::tgamma(1 + 2 / k);
          m               = 0.01 * g1;
          s               = 0.01 * std::sqrt(g2 - g1 * g1);
        }
      std::cout << distribution << ": " << n << " bonds, mean " << mean
                << " (expected " << m << "), standard deviation " << sd
                << " (expected " << s << ")" << std::endl;
      perideal_tests::check(std::abs(mean - m) < 4 * s / std::sqrt(n),
                            distribution +
                              ": sample mean within 4 standard errors");
      perideal_tests::check(std::abs(sd - s) < 4 * s / std::sqrt(2. * n),
                            distribution +
                              ": sample spread within 4 standard errors");
    }
}
