#include <perideal/base/huge_pages.h>
#include <perideal/base/input_error.h>
#include <perideal/base/parameter_tools.h>
#include <perideal/damage/bond_failure.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/parallel.h>
#include <deal.II/base/utilities.h>

#include <cmath>

namespace perideal
{
  namespace Damage
  {
    using dealii::SymmetricTensor;

    double
    equivalent_strain(const SymmetricTensor<2, 3> &E)
    {
      const SymmetricTensor<2, 3> e = dealii::deviator(E);
      return std::sqrt(2. / 3. * (e * e));
    }



    double
    volumetric_strain(const SymmetricTensor<2, 3> &E, const bool small_strain)
    {
      const double I1 = dealii::first_invariant(E);
      if (small_strain)
        return I1;
      return I1 + dealii::second_invariant(E) + dealii::third_invariant(E);
    }



    double
    critical_stretch_from_fracture_energy(const double G_c,
                                          const double K,
                                          const double delta)
    {
      return std::sqrt(5. * G_c / (9. * K * delta));
    }



    SymmetricTensor<2, 3>
    bond_strain_with_stretch(const SymmetricTensor<2, 3> &E_average,
                             const dealii::Tensor<1, 3>  &xi,
                             const dealii::Tensor<1, 3>  &Y)
    {
      const double                xi2 = xi.norm_square();
      const dealii::Tensor<1, 3>  n   = xi / std::sqrt(xi2);
      const double                s   = 0.5 * (Y.norm_square() - xi2) / xi2;
      const SymmetricTensor<2, 3> nn =
        dealii::symmetrize(dealii::outer_product(n, n));
      return E_average + (s - n * (E_average * n)) * nn;
    }



    namespace
    {
      /**
       * E_eq(E_b)^2 with the bond stretch on raw data: E_i and E_j as the
       * six unrolled entries of a SymmetricTensor (00, 11, 22, 01, 02, 12),
       * xi and Y as components. With Ebar = (E_i + E_j)/2, D = s -
       * n.Ebar.n and dev(n (x) n) of norm^2 2/3: |dev E_b|^2 = |dev
       * Ebar|^2 + 2 D (n.Ebar.n - tr/3) + 2/3 D^2, E_eq^2 = 2/3 |dev
       * E_b|^2. Symmetric in (i, xi, Y) <-> (j, -xi, -Y) in floating point.
       */
      inline double
      equivalent_strain_squared_with_stretch(const double *Ei,
                                             const double *Ej,
                                             const double  x0,
                                             const double  x1,
                                             const double  x2,
                                             const double  inv_xi2,
                                             const double  s)
      {
        const double e00 = 0.5 * (Ei[0] + Ej[0]), e11 = 0.5 * (Ei[1] + Ej[1]),
                     e22 = 0.5 * (Ei[2] + Ej[2]), e01 = 0.5 * (Ei[3] + Ej[3]),
                     e02 = 0.5 * (Ei[4] + Ej[4]), e12 = 0.5 * (Ei[5] + Ej[5]);
        const double xiExi =
          e00 * x0 * x0 + e11 * x1 * x1 + e22 * x2 * x2 +
          2. * (e01 * x0 * x1 + e02 * x0 * x2 + e12 * x1 * x2);
        const double EE = e00 * e00 + e11 * e11 + e22 * e22 +
                          2. * (e01 * e01 + e02 * e02 + e12 * e12);
        const double tr  = e00 + e11 + e22;
        const double nEn = xiExi * inv_xi2;
        const double D   = s - nEn;
        return 2. / 3. *
               (EE - tr * tr / 3. + 2. * D * (nEn - tr / 3.) + 2. / 3. * D * D);
      }
    } // namespace



    double
    equivalent_strain_squared_with_stretch(const SymmetricTensor<2, 3> &E_i,
                                           const SymmetricTensor<2, 3> &E_j,
                                           const dealii::Tensor<1, 3>  &xi,
                                           const dealii::Tensor<1, 3>  &Y)
    {
      double ei[6], ej[6];
      for (unsigned int k = 0; k < 6; ++k)
        {
          ei[k] = E_i.access_raw_entry(k);
          ej[k] = E_j.access_raw_entry(k);
        }
      const double xi2 = xi.norm_square(), inv = 1. / xi2;
      return equivalent_strain_squared_with_stretch(
        ei, ej, xi[0], xi[1], xi[2], inv, 0.5 * (Y.norm_square() - xi2) * inv);
    }



    std::string
    BondFailure::criterion_names()
    {
      return "equivalent strain, volumetric strain, critical stretch";
    }



    std::string
    BondFailure::criteria_description() const
    {
      std::string list;
      auto        add = [&](const bool on, const char *name) {
        if (on)
          list += (list.empty() ? "" : ", ") + std::string(name);
      };
      add(use_equivalent, "equivalent strain");
      add(use_volumetric, "volumetric strain");
      add(use_stretch, "critical stretch");
      return list;
    }



    void
    BondFailure::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      const BondFailure defaults;
      std::string       criteria;
      for (const auto &[name, used] :
           {std::make_pair("equivalent strain", defaults.use_equivalent),
            std::make_pair("volumetric strain", defaults.use_volumetric),
            std::make_pair("critical stretch", defaults.use_stretch)})
        if (used)
          criteria += (criteria.empty() ? "" : ", ") + std::string(name);
      prm.enter_subsection("Damage");
      prm.declare_entry("Failure criteria",
                        criteria,
                        Anything(),
                        "Comma-separated list of bond failure criteria, any "
                        "of: " +
                          criterion_names() +
                          ". A bond breaks when any of them exceeds its "
                          "critical value. Empty: no failure.");
      prm.declare_entry("Seed",
                        std::to_string(defaults.equivalent.seed),
                        Integer(0),
                        "Seed of the per-bond critical values.");
      prm.declare_entry(
        "Bond strain",
        defaults.with_bond_stretch ? "endpoint average with bond stretch" :
                                     "endpoint average",
        Selection("endpoint average|endpoint average with bond stretch"),
        "Strain tensor of a bond for the equivalent- and volumetric-strain "
        "criteria. 'endpoint average': (E_i + E_j)/2 (Warren et al. 2009). "
        "'endpoint average with bond stretch': the same with its component "
        "along the bond replaced by the bond's own Green strain; equal for "
        "affine motion, but it also breaks bonds that span an opened crack "
        "between two unloaded nodes, which the average never does.");
      prm.declare_entry("Minimum fragment size",
                        std::to_string(defaults.minimum_fragment_size),
                        Integer(0),
                        "A fragment (connected set of nodes joined by intact "
                        "bonds) is counted if it has more nodes than this.");
      prm.enter_subsection("Equivalent strain");
      CriticalValueDistribution::declare_parameters(prm);
      prm.leave_subsection();
      prm.enter_subsection("Volumetric strain");
      CriticalValueDistribution::declare_parameters(prm);
      prm.declare_entry("Small strain",
                        defaults.small_strain ? "true" : "false",
                        Bool(),
                        "Use I1 alone instead of I1 + I2 + I3.");
      prm.leave_subsection();
      prm.enter_subsection("Critical stretch");
      CriticalValueDistribution::declare_parameters(prm);
      prm.declare_entry("Fracture energy",
                        Base::to_string(defaults.fracture_energy),
                        Double(0),
                        "If > 0, the critical stretch (the mean or scale of "
                        "its distribution) is sqrt(5 G_c / (9 K delta)) "
                        "[G_c in J/m^2] instead of Critical value.");
      prm.leave_subsection();
      prm.leave_subsection();
    }



    void
    BondFailure::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Damage");
      const std::string list = prm.get("Failure criteria");
      for (const std::string &name : dealii::Utilities::split_string_list(list))
        {
          if (name == "equivalent strain")
            use_equivalent = true;
          else if (name == "volumetric strain")
            use_volumetric = true;
          else if (name == "critical stretch")
            use_stretch = true;
          else if (!name.empty())
            throw InputError("Damage/Failure criteria",
                             "unknown criterion '" + name +
                               "'; allowed: " + criterion_names());
        }
      with_bond_stretch =
        prm.get("Bond strain") == "endpoint average with bond stretch";
      const auto seed       = prm.get_integer("Seed");
      minimum_fragment_size = prm.get_integer("Minimum fragment size");
      prm.enter_subsection("Equivalent strain");
      equivalent.parse_parameters(prm, "Damage/Equivalent strain");
      prm.leave_subsection();
      prm.enter_subsection("Volumetric strain");
      volumetric.parse_parameters(prm, "Damage/Volumetric strain");
      small_strain = prm.get_bool("Small strain");
      prm.leave_subsection();
      prm.enter_subsection("Critical stretch");
      stretch.parse_parameters(prm, "Damage/Critical stretch");
      fracture_energy = prm.get_double("Fracture energy");
      prm.leave_subsection();
      prm.leave_subsection();
      equivalent.seed = volumetric.seed = stretch.seed = seed;
      equivalent.stream                                = 1;
      volumetric.stream                                = 2;
      stretch.stream                                   = 3;
    }



    void
    BondFailure::initialize(const BondView                   &bonds,
                            const std::vector<std::uint64_t> &gid,
                            const double                      horizon,
                            const double                      bulk_modulus)
    {
      if (use_stretch && fracture_energy > 0)
        stretch.mean = critical_stretch_from_fracture_energy(fracture_energy,
                                                             bulk_modulus,
                                                             horizon);
      // A constant critical value needs no per-bond copy.
      auto draw = [&](const CriticalValueDistribution &dist,
                      std::vector<double>             &values) {
        values.clear();
        if (dist.kind == "constant")
          return;
        Base::reserve_on_huge_pages(values, bonds.n_bonds);
        values.resize(bonds.n_bonds);
        for (unsigned int i = 0; i < bonds.n_owned; ++i)
          for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
            values[b] = dist.value(gid[i], gid[bonds.neighbor[b]]);
      };
      if (use_equivalent)
        draw(equivalent, equivalent_crit);
      if (use_volumetric)
        draw(volumetric, volumetric_crit);
      if (use_stretch)
        draw(stretch, stretch_crit);
    }



    std::vector<double>
    BondFailure::critical_values(const std::string &criterion,
                                 const unsigned int n_bonds) const
    {
      const bool volumetric_asked       = criterion == "volumetric strain";
      const bool stretch_asked          = criterion == "critical stretch";
      const std::vector<double> &values = volumetric_asked ? volumetric_crit :
                                          stretch_asked    ? stretch_crit :
                                                             equivalent_crit;
      const CriticalValueDistribution &dist = volumetric_asked ? volumetric :
                                              stretch_asked    ? stretch :
                                                                 equivalent;
      if (values.empty())
        return std::vector<double>(n_bonds, dist.mean);
      return values;
    }



    void
    BondFailure::find_broken_bonds(
      const BondView                           &bonds,
      const std::vector<SymmetricTensor<2, 3>> &strain,
      std::vector<std::uint8_t>                &lost_bond)
    {
      if (!active())
        return;
      const unsigned int n_owned = bonds.n_owned;
      const unsigned int n_local = strain.size();
      node_bound.resize(n_local);
      lost_bond.assign(n_owned, 0);

      dealii::parallel::apply_to_subranges(
        0u,
        n_local,
        [&](const unsigned int begin, const unsigned int end) {
          for (unsigned int i = begin; i < end; ++i)
            {
              node_bound[i] = equivalent_strain(strain[i]);
              // With the bond stretch: b_i = E_eq(E_i) + 2/3 |E_i|, so that
              // E_eq(E_b) <= (b_i + b_j)/2 + 2/3 |s| (below).
              if (with_bond_stretch)
                node_bound[i] += 2. / 3. * strain[i].norm();
            }
        },
        256);

      // The equivalent strain is a norm of the deviator, hence convex:
      // E_eq((E_i + E_j)/2) <= (E_eq(E_i) + E_eq(E_j))/2, which lets most
      // bonds be passed over without forming E_b. With the bond stretch,
      // E_eq(E_b) <= E_eq(Ebar) + 2/3 |s - n.Ebar.n| and |n.Ebar.n| <=
      // |Ebar| give the pass-over bound (b_i + b_j)/2 + 2/3 |s|.
      const double eq_floor     = use_equivalent ? equivalent.lower_bound() : 0;
      const dealii::Point<3> *X = bonds.reference_position;
      const dealii::Point<3> *y = bonds.current_position;
      // Every intact bond of an attached owned node, in parallel: break it
      // (this direction only; node j decides the reverse bond identically,
      // as every test is symmetric in i and j) if test(j, b) says so, where
      // test = test_for(i) holds what the bonds of node i share.
      auto break_bonds_where = [&](const auto &test_for,
                                   const auto &passes_over_node) {
        dealii::parallel::apply_to_subranges(
          0u,
          n_owned,
          [&](const unsigned int begin, const unsigned int end) {
            for (unsigned int i = begin; i < end; ++i)
              {
                if (bonds.detached[i] ||
                    (bonds.passed_over && bonds.passed_over[i]) ||
                    passes_over_node(i))
                  continue;
                const auto test = test_for(i);
                for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1];
                     ++b)
                  if (bonds.intact[b] && test(bonds.neighbor[b], b))
                    {
                      bonds.intact[b] = 0;
                      lost_bond[i]    = 1;
                    }
              }
          },
          256);
      };

      // The largest bound of all local nodes: a node i whose own bound
      // with it, (b_i + b_max)/2, stays below the floor has no bond to test
      // (endpoint average).
      double b_max = 0;
      for (unsigned int i = 0; i < n_local; ++i)
        b_max = std::max(b_max, node_bound[i]);

      // The equivalent strain with the bond stretch on raw arrays (twice as
      // fast as through the tensor classes).
      static_assert(sizeof(SymmetricTensor<2, 3>) == 6 * sizeof(double),
                    "raw access to the six strain entries");
      const double *E =
        strain.empty() ? nullptr : &strain[0].access_raw_entry(0);
      const double *bnd = node_bound.data();
      // Per-bond critical values, or one for all (constant distribution).
      const double *crit =
        equivalent_crit.empty() ? nullptr : equivalent_crit.data();
      const double            crit_all = equivalent.mean;
      const dealii::Point<3> *Xp       = X;
      const dealii::Point<3> *yp       = y;
      auto equivalent_with_stretch_for = [=](const unsigned int i) {
        const double  X0 = Xp[i][0], X1 = Xp[i][1], X2 = Xp[i][2];
        const double  y0 = yp[i][0], y1 = yp[i][1], y2 = yp[i][2];
        const double *Ei = E + 6 * i;
        const double  bi = bnd[i];
        return [=](const unsigned int j, const unsigned int b) {
          const double x0 = Xp[j][0] - X0, x1 = Xp[j][1] - X1,
                       x2 = Xp[j][2] - X2;
          const double Y0 = yp[j][0] - y0, Y1 = yp[j][1] - y1,
                       Y2  = yp[j][2] - y2;
          const double xi2 = x0 * x0 + x1 * x1 + x2 * x2;
          const double Y2s = Y0 * Y0 + Y1 * Y1 + Y2 * Y2;
          // The pass-over bound (b_i + b_j)/2 + 2/3 |s| <= floor times
          // |xi|^2 > 0: no division for the bonds it passes over.
          if ((0.5 * (bi + bnd[j]) - eq_floor) * xi2 +
                1. / 3. * std::abs(Y2s - xi2) <=
              0)
            return false;
          const double inv = 1. / xi2;
          const double s   = 0.5 * (Y2s - xi2) * inv;
          const double c   = crit ? crit[b] : crit_all;
          return equivalent_strain_squared_with_stretch(
                   Ei, E + 6 * j, x0, x1, x2, inv, s) > c * c;
        };
      };
      auto equivalent_for = [&](const unsigned int i) {
        return [&, i](const unsigned int j, const unsigned int b) {
          return 0.5 * (node_bound[i] + node_bound[j]) > eq_floor &&
                 equivalent_strain(0.5 * (strain[i] + strain[j])) >
                   (crit ? crit[b] : crit_all);
        };
      };

      // One criterion alone (the common case) gets a loop of its own.
      if (use_equivalent && !use_volumetric && !use_stretch)
        {
          if (with_bond_stretch)
            break_bonds_where(equivalent_with_stretch_for,
                              [](const unsigned int) { return false; });
          else
            break_bonds_where(equivalent_for, [&](const unsigned int i) {
              return 0.5 * (node_bound[i] + b_max) <= eq_floor;
            });
        }
      else
        break_bonds_where(
          [&](const unsigned int i) {
            return [&,
                    i,
                    equivalent_with_stretch = equivalent_with_stretch_for(i),
                    equivalent = equivalent_for(i)](const unsigned int j,
                                                    const unsigned int b) {
              if (use_equivalent &&
                  (with_bond_stretch ? equivalent_with_stretch(j, b) :
                                       equivalent(j, b)))
                return true;
              if (use_volumetric)
                {
                  const SymmetricTensor<2, 3> E_b =
                    with_bond_stretch ?
                      bond_strain_with_stretch(0.5 * (strain[i] + strain[j]),
                                               X[j] - X[i],
                                               y[j] - y[i]) :
                      0.5 * (strain[i] + strain[j]);
                  if (volumetric_strain(E_b, small_strain) >
                      (volumetric_crit.empty() ? volumetric.mean :
                                                 volumetric_crit[b]))
                    return true;
                }
              if (use_stretch)
                {
                  const double r = X[i].distance(X[j]);
                  if ((y[i].distance(y[j]) - r) / r >
                      (stretch_crit.empty() ? stretch.mean : stretch_crit[b]))
                    return true;
                }
              return false;
            };
          },
          [](const unsigned int) { return false; });
    }
  } // namespace Damage
} // namespace perideal
