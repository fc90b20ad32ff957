#ifndef perideal_tests_coupling_notched_common_h
#define perideal_tests_coupling_notched_common_h

// Helper of the coupled notched-bar tests: run a coupled notched scene step
// by step and collect the figures that are compared with its all-PD
// counterpart.

#include <perideal/app/simulation.h>
#include <perideal/pd/fragments.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

#include <cmath>
#include <iostream>
#include <string>

namespace perideal_tests
{
  struct NotchedFigures
  {
    double t_first = -1, first_distance = 0, t_separated = -1;
    /** Largest |x| of a damaged node at the check time. */
    double        max_x       = 0;
    bool          ends_slaved = false, only_free = true;
    bool          ends_apart  = false;
    unsigned int  n_fragments = 0;
    unsigned long n_broken    = 0;
  };

  /** Distance to the nearer notch tip (the notch of the notched bars). */
  inline double
  distance_to_tips(const dealii::Point<3> &p)
  {
    const double dx = std::max(std::abs(p[0]) - 2.566e-3, 0.);
    const double dy = std::abs(p[1]) - 6.415e-3;
    return std::sqrt(dx * dx + dy * dy);
  }

  /**
   * Run prm/@p scene for @p n_steps steps of 5e-8 s; the ends are judged
   * by the slaved nodes nearest to (-+x_end, 0, 0), the damage extent at
   * step @p check_step.
   */
  inline NotchedFigures
  run_coupled_notched(const std::string &scene,
                      const unsigned int n_steps,
                      const double       x_end,
                      const unsigned int check_step)
  {
    using namespace perideal;
    dealii::ParameterHandler prm;
    App::declare_all_parameters(prm);
    App::read_parameter_file(prm, std::string(SOURCE_DIR) + "/../prm/" + scene);
    std::ostringstream        sink;
    dealii::TimerOutput       timer(sink,
                              dealii::TimerOutput::never,
                              dealii::TimerOutput::wall_times);
    App::Simulation           sim(prm, timer);
    auto                     &pd    = *sim.pd_region();
    auto                     &model = pd.get_model();
    const auto               &nodes = model.get_nodes();
    const auto               &bonds = model.get_bonds();
    const double              dt    = 5e-8;
    std::vector<std::uint8_t> slaved(nodes.n_owned, 0);
    for (const unsigned int i : pd.slaved_nodes())
      slaved[i] = 1;
    const auto left =
      PD::nearest_node(nodes, dealii::Point<3>(-x_end, 0, 0)).first;
    const auto right =
      PD::nearest_node(nodes, dealii::Point<3>(x_end, 0, 0)).first;

    NotchedFigures r;
    r.ends_slaved = slaved[left] && slaved[right];
    sim.get_integrator().initialize(dt);
    for (unsigned int n = 1; n <= n_steps; ++n)
      {
        sim.get_integrator().advance((n - 1) * dt, dt);
        const double t = n * dt;
        if (r.t_first < 0 && pd.n_broken_bonds() > 0)
          {
            r.t_first = t;
            for (unsigned int i = 0; i < nodes.n_owned; ++i)
              if (model.damage(i) > 0)
                r.first_distance =
                  std::max(r.first_distance,
                           distance_to_tips(nodes.reference_position[i]));
          }
        if (r.t_separated < 0 && r.t_first > 0 && n % 5 == 0)
          {
            const auto l = PD::fragment_labels(bonds, nodes.n_owned);
            if (l[left] != l[right])
              r.t_separated = t;
          }
        if (n == check_step)
          for (unsigned int i = 0; i < nodes.n_owned; ++i)
            if (model.damage(i) > 0)
              r.max_x =
                std::max(r.max_x, std::abs(nodes.reference_position[i][0]));
      }
    for (unsigned int i = 0; i < nodes.n_owned; ++i)
      for (unsigned int b = bonds.offset[i]; b < bonds.offset[i + 1]; ++b)
        if (!bonds.intact[b] && (slaved[i] || slaved[bonds.neighbor[b]]))
          r.only_free = false;
    const auto label = PD::fragment_labels(bonds, nodes.n_owned);
    r.ends_apart     = label[left] != label[right];
    r.n_fragments    = PD::count_fragments(bonds, nodes.n_owned, 10);
    r.n_broken       = pd.n_broken_bonds();
    std::cout << scene << ": first broken bond at " << r.t_first
              << " s, at most " << r.first_distance
              << " m from a tip; ends apart from " << r.t_separated << " s; "
              << r.n_broken << " broken bonds, " << r.n_fragments
              << " fragments at the end; damage at step " << check_step
              << " reaches |x| = " << r.max_x << " m" << std::endl;
    return r;
  }

  /** The statements of issue 10 on a coupled notched bar against the
   * all-PD times @p t_first and @p t_separated. */
  inline void
  check_against_all_pd(const NotchedFigures &r,
                       const double          t_first,
                       const double          t_separated,
                       const double          max_x)
  {
    const double spacing = 2.566e-3;
    check(r.ends_slaved, "the end nodes checked follow the finite elements");
    check(std::abs(r.t_first - t_first) <= 0.05 * t_first,
          "first broken bond within 5% of the all-PD time");
    check(r.first_distance <= 2 * spacing,
          "first broken bonds within two spacings of a notch tip");
    check(std::abs(r.t_separated - t_separated) <= 0.05 * t_separated,
          "separation within 5% of the all-PD time");
    check(r.only_free,
          "broken bonds only between unslaved nodes of the PD zone");
    check(r.max_x > 0 && r.max_x <= max_x,
          "damage only near the notch plane, as all-PD");
    check(r.n_fragments == 2 && r.ends_apart,
          "two fragments at the end, one end in each");
  }
} // namespace perideal_tests

#endif
