// Warren et al. (2009) section 4.2 through prm/velocity_gradient_bar.prm
// (3600 nodes, dt = 5e-8 s, to 8 us). Expected values: the 1D series
// solution of a bar fixed at 0 and free at l with initial velocity
// 100 x / l (computed here), compared at the probe nodes' reference x; the
// RMS difference over time of u_x and v_x must be at most 3% of the
// quantity's maximum magnitude. At 0.127 m the state is uniaxial stress
// (L = diag(394, -130, -130) has the ratio nu = 0.33), so the slope of
// sigma_xx against E_xx is E within 2% and |sigma_yy|, |sigma_zz| stay below
// 2% of max |sigma_xx|.

#include <perideal/app/application.h>

#include <deal.II/base/mpi.h>

#include "tests.h"

using namespace dealii;

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  perideal_tests::initlog();
  const std::string file =
    std::string(SOURCE_DIR) + "/../prm/velocity_gradient_bar.prm";
  const int code =
    perideal_tests::run_scene_quietly(file, {{"Output/Directory", "bar"}});
  perideal_tests::check(code == 0, "run completes");

  const double E = 69e9, rho = 2710, c = std::sqrt(E / rho), l = 0.254;
  const auto   rows = perideal_tests::read_csv("bar/probes.csv");
  for (unsigned int p = 0; p < 3; ++p)
    {
      const auto         err = perideal_tests::bar_probe_errors(rows, p, c, l);
      const unsigned int n   = err.n;
      const double       rms_u = err.rms_u, rms_v = err.rms_v;
      double             sxx_max = 0, lateral_max = 0, see = 0, sss = 0;
      for (const auto &r : rows)
        if (r.at("probe") == p)
          {
            sxx_max     = std::max(sxx_max, std::abs(r.at("sigma_xx")));
            lateral_max = std::max({lateral_max,
                                    std::abs(r.at("sigma_yy")),
                                    std::abs(r.at("sigma_zz"))});
            see += r.at("E_xx") * r.at("E_xx");
            sss += r.at("sigma_xx") * r.at("E_xx");
          }
      const std::string at = " at x = " + std::to_string(p == 0 ? 0.051 :
                                                         p == 1 ? 0.127 :
                                                                  0.254);
      perideal_tests::check(n == 161, "161 output times" + at);
      perideal_tests::check(rms_u <= 0.03,
                            "u_x RMS error <= 3%" + at,
                            std::to_string(rms_u));
      perideal_tests::check(rms_v <= 0.03,
                            "v_x RMS error <= 3%" + at,
                            std::to_string(rms_v));
      if (p == 1)
        {
          // Least-squares slope through the origin.
          const double slope = sss / see;
          std::cout << "slope of sigma_xx against E_xx " << slope / 1e9
                    << " GPa, max |sigma_lateral| / max |sigma_xx| "
                    << lateral_max / sxx_max << std::endl;
          perideal_tests::check(std::abs(slope - E) <= 0.02 * E,
                                "slope sigma_xx / E_xx within 2% of E",
                                std::to_string(slope));
          perideal_tests::check(lateral_max <= 0.02 * sxx_max,
                                "uniaxial stress: lateral below 2%",
                                std::to_string(lateral_max / sxx_max));
        }
    }
}
