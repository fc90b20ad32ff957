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
      /** Two doubles in one SSE2 register (GCC/Clang vector extension):
       * the failure loop tests two bonds at once, each lane doing the
       * scalar operations. */
      using Pair = double __attribute__((vector_size(16)));

      /**
       * 18 E_eq(E_b)^2 |xi|^4 with the bond stretch, without a division.
       * With A = E_i + E_j = 2 Ebar (six entries 00, 11, 22, 01, 02, 12),
       * D = s - n.Ebar.n and dev(n (x) n) of norm^2 2/3,
       *   E_eq(E_b)^2 = 2/3 (|dev Ebar|^2 + 2 D (n.Ebar.n - tr Ebar/3)
       *                      + 2/3 D^2);
       * times 18 |xi|^4, with q = xi.A.xi and G = 2 D |xi|^2 = |Y|^2 -
       * |xi|^2 - q:
       *   (3 |A|^2 - (tr A)^2) |xi|^4 + 2 G (3 q - tr A |xi|^2) + 2 G^2.
       * Symmetric in (i, xi, Y) <-> (j, -xi, -Y) in floating point, so
       * both directions of a bond decide alike. T is double or Pair: the
       * failure loop's lanes and the scalar paths give the same bits.
       */
      template <typename T>
      inline T
      scaled_equivalent_strain_squared(const T (&Ei)[6],
                                       const T (&Ej)[6],
                                       const T x0,
                                       const T x1,
                                       const T x2,
                                       const T Y2s,
                                       T      &xi2)
      {
        const T two = T{} + 2., three = T{} + 3.;
        T       A[6];
        for (unsigned int k = 0; k < 6; ++k)
          A[k] = Ei[k] + Ej[k];
        const T p0 = x0 * x0, p1 = x1 * x1, p2 = x2 * x2;
        xi2 = p0 + p1 + p2;
        const T q =
          A[0] * p0 + A[1] * p1 + A[2] * p2 +
          two * (A[3] * (x0 * x1) + A[4] * (x0 * x2) + A[5] * (x1 * x2));
        const T AA = A[0] * A[0] + A[1] * A[1] + A[2] * A[2] +
                     two * (A[3] * A[3] + A[4] * A[4] + A[5] * A[5]);
        const T trA = A[0] + A[1] + A[2];
        const T G   = (Y2s - xi2) - q;
        return (three * AA - trA * trA) * (xi2 * xi2) +
               two * G * (three * q - trA * xi2) + two * G * G;
      }

      /** E_eq(E_b)^2 > c^2 for one bond, on raw arrays (the scalar path). */
      inline bool
      exceeds_equivalent_with_stretch(const double *Ei,
                                      const double *Ej,
                                      const double  x0,
                                      const double  x1,
                                      const double  x2,
                                      const double  Y2s,
                                      const double  c)
      {
        double ei[6], ej[6], xi2;
        for (unsigned int k = 0; k < 6; ++k)
          {
            ei[k] = Ei[k];
            ej[k] = Ej[k];
          }
        const double value =
          scaled_equivalent_strain_squared(ei, ej, x0, x1, x2, Y2s, xi2);
        return value > 18. * (c * c) * (xi2 * xi2);
      }

      /** Set a flag byte that other threads may set too. */
      inline void
      set_flag(std::uint8_t &flag)
      {
        __atomic_store_n(&flag, std::uint8_t(1), __ATOMIC_RELAXED);
      }

      /**
       * The equivalent-strain criterion with the bond stretch alone: each
       * pair of directed bonds i->j, j->i of owned nodes once, from the
       * node of smaller local index, which marks both (the test is
       * symmetric in i and j to the bit); a bond to a ghost once from here
       * (its owner decides the reverse alike), and a bond to a node passed
       * over in this call from here alone. Two bonds at a time and without
       * a branch per bond: in the loaded bulk no cheap bound passes over
       * most bonds, and a data-dependent branch per bond mispredicts; the
       * exact test costs less. The last bond of an odd count fills both
       * lanes. Marks broken bonds and sets lost_bond as
       * BondFailure::find_broken_bonds() does; @p E holds the six raw
       * strain entries of each local node, @p crit the critical value per
       * directed bond (nullptr: @p crit_all for all).
       */
      void
      break_bond_pairs_with_stretch(const BondView            &bonds,
                                    const double              *E,
                                    const double              *crit,
                                    const double               crit_all,
                                    std::vector<std::uint8_t> &lost_bond)
      {
        auto splat = [](const double a) { return Pair{a, a}; };
        // Local copies: the byte stores to intact would otherwise make the
        // compiler reload every pointer after each of them.
        const double *const       X        = &bonds.reference_position[0][0];
        const double *const       y        = &bonds.current_position[0][0];
        const unsigned int *const offset   = bonds.offset;
        const unsigned int *const neighbor = bonds.neighbor;
        const std::uint8_t *const detached = bonds.detached;
        const std::uint8_t *const passed   = bonds.passed_over;
        std::uint8_t *const       intact   = bonds.intact;
        std::uint8_t *const       lost_at  = lost_bond.data();
        const Pair                c_all    = splat(crit_all);
        const unsigned int        n_owned  = bonds.n_owned;
        // Break j->i, the reverse of a bond i->j broken here (j does not
        // test it: it tests the bonds to larger indices). Not for a ghost
        // j, whose owner decides alike, nor for a j passed over, which
        // tests its own bonds later.
        auto break_reverse = [=](const unsigned int i, const unsigned int j) {
          if (j >= n_owned || (passed && passed[j]))
            return;
          for (unsigned int r = offset[j]; r < offset[j + 1]; ++r)
            if (neighbor[r] == i)
              {
                intact[r] = 0;
                set_flag(lost_at[j]);
                return;
              }
        };
        dealii::parallel::apply_to_subranges(
          0u,
          n_owned,
          [=](const unsigned int begin, const unsigned int end) {
            // The bonds node i evaluates (a work array per thread).
            thread_local std::vector<unsigned int> evaluated;
            for (unsigned int i = begin; i < end; ++i)
              {
                if (detached[i] || (passed && passed[i]))
                  continue;
                const unsigned int first = offset[i], last = offset[i + 1];
                if (evaluated.size() < last - first)
                  evaluated.resize(last - first);
                unsigned int *const list = evaluated.data();
                unsigned int        n    = 0;
                // Ghosts come after the owned nodes: j > i holds for them.
                if (passed)
                  for (unsigned int b = first; b < last; ++b)
                    {
                      list[n] = b;
                      n += (neighbor[b] > i) | passed[neighbor[b]];
                    }
                else
                  for (unsigned int b = first; b < last; ++b)
                    {
                      list[n] = b;
                      n += neighbor[b] > i;
                    }

                const double *const Xi_p  = X + 3 * std::size_t(i);
                const double *const yi_p  = y + 3 * std::size_t(i);
                const double *const Ei_p  = E + 6 * std::size_t(i);
                const Pair          Xi[3] = {splat(Xi_p[0]),
                                             splat(Xi_p[1]),
                                             splat(Xi_p[2])};
                const Pair          yi[3] = {splat(yi_p[0]),
                                             splat(yi_p[1]),
                                             splat(yi_p[2])};
                Pair                Ei[6];
                for (unsigned int k = 0; k < 6; ++k)
                  Ei[k] = splat(Ei_p[k]);
                std::uint8_t lost = 0;
                for (unsigned int k = 0; k < n; k += 2)
                  {
                    const unsigned int  b0 = list[k];
                    const unsigned int  b1 = list[k + 1 < n ? k + 1 : k];
                    const std::size_t   j0 = neighbor[b0], j1 = neighbor[b1];
                    const double *const X0 = X + 3 * j0, *const X1 = X + 3 * j1;
                    const double *const y0 = y + 3 * j0, *const y1 = y + 3 * j1;
                    const double *const E0 = E + 6 * j0, *const E1 = E + 6 * j1;
                    Pair x[3], Y[3], Ej[6];
                    for (unsigned int a = 0; a < 3; ++a)
                      {
                        x[a] = Pair{X0[a], X1[a]} - Xi[a];
                        Y[a] = Pair{y0[a], y1[a]} - yi[a];
                      }
                    for (unsigned int k = 0; k < 6; ++k)
                      Ej[k] = Pair{E0[k], E1[k]};
                    const Pair Y2s = Y[0] * Y[0] + Y[1] * Y[1] + Y[2] * Y[2];
                    const Pair c   = crit ? Pair{crit[b0], crit[b1]} : c_all;
                    const Pair c18 = 18. * (c * c);
                    Pair       xi2;
                    const auto exceeds =
                      scaled_equivalent_strain_squared(
                        Ei, Ej, x[0], x[1], x[2], Y2s, xi2) > c18 * (xi2 * xi2);
                    // A branch on a new break alone: bonds already broken
                    // keep exceeding the criterion, and a branch on that
                    // would mispredict along the crack. A bond and its
                    // reverse share their status (both break together, and
                    // a detaching node breaks both), so the reverse is
                    // looked for only when the bond breaks now.
                    const std::uint8_t k0 = exceeds[0] & 1, k1 = exceeds[1] & 1;
                    const std::uint8_t new0 = intact[b0] & k0,
                                       new1 = intact[b1] & k1;
                    if (new0 | new1)
                      {
                        lost = 1;
                        intact[b0] &= std::uint8_t(~k0);
                        intact[b1] &= std::uint8_t(~k1);
                        if (new0)
                          break_reverse(i, j0);
                        if (new1 && b1 != b0)
                          break_reverse(i, j1);
                      }
                  }
                if (lost)
                  set_flag(lost_at[i]);
              }
          },
          256);
      }
    } // namespace



    double
    equivalent_strain_squared_with_stretch(const SymmetricTensor<2, 3> &E_i,
                                           const SymmetricTensor<2, 3> &E_j,
                                           const dealii::Tensor<1, 3>  &xi,
                                           const dealii::Tensor<1, 3>  &Y)
    {
      double ei[6], ej[6], xi2;
      for (unsigned int k = 0; k < 6; ++k)
        {
          ei[k] = E_i.access_raw_entry(k);
          ej[k] = E_j.access_raw_entry(k);
        }
      return scaled_equivalent_strain_squared(
               ei, ej, xi[0], xi[1], xi[2], Y.norm_square(), xi2) /
             (18. * xi2 * xi2);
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
        Base::resize_on_huge_pages(values, bonds.n_bonds);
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
      lost_bond.assign(n_owned, 0);
      static_assert(sizeof(SymmetricTensor<2, 3>) == 6 * sizeof(double),
                    "raw access to the six strain entries");
      const double *E =
        strain.empty() ? nullptr : &strain[0].access_raw_entry(0);
      // Per-bond critical values, or one for all (constant distribution).
      const double *crit =
        equivalent_crit.empty() ? nullptr : equivalent_crit.data();
      const double crit_all = equivalent.mean;

      // One criterion alone (the common case) gets a loop of its own; with
      // the bond stretch it needs no bound.
      const bool equivalent_alone =
        use_equivalent && !use_volumetric && !use_stretch;
      if (equivalent_alone && with_bond_stretch)
        {
          break_bond_pairs_with_stretch(bonds, E, crit, crit_all, lost_bond);
          return;
        }

      node_bound.resize(n_local);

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

      const double           *bnd      = node_bound.data();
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
          return exceeds_equivalent_with_stretch(
            Ei, E + 6 * j, x0, x1, x2, Y2s, crit ? crit[b] : crit_all);
        };
      };
      auto equivalent_for = [&](const unsigned int i) {
        return [&, i](const unsigned int j, const unsigned int b) {
          return 0.5 * (node_bound[i] + node_bound[j]) > eq_floor &&
                 equivalent_strain(0.5 * (strain[i] + strain[j])) >
                   (crit ? crit[b] : crit_all);
        };
      };

      if (equivalent_alone)
        break_bonds_where(equivalent_for, [&](const unsigned int i) {
          return 0.5 * (node_bound[i] + b_max) <= eq_floor;
        });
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
