// Warren et al. (2009) section 4.1 through prm/stretch_rotate.prm: uniaxial
// strain 1e-3 (E = 200 GPa, nu = 0.3), held, then rotated 90 degrees about
// x2. Expected: sigma = R sigma0 R^T with sigma0 = diag(lambda + 2 mu,
// lambda, lambda) 1e-3 = diag(269.2, 115.4, 115.4) MPa and R the imposed
// rotation; sigma_xz = (269.2 - 115.4)/2 = 76.9 MPa at 45 degrees; the von
// Mises stress is invariant. Tolerance 0.5%: relative for components above
// 1 MPa, else of 269.2 MPa. Run with 10, 100 and 1000 steps per 90 degrees.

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
    std::string(SOURCE_DIR) + "/../prm/stretch_rotate.prm";
  const double T = M_PI / 2 / 3.5e5; // time of the 90-degree rotation
  const double a = 269.2e6, b = 115.4e6;

  for (const unsigned int n : {10u, 100u, 1000u})
    {
      const std::string dir = "stretch_rotate_" + std::to_string(n);
      const int         code =
        perideal_tests::run_scene_quietly(file,
                                          {{"Simulation/Time step",
                                            perideal_tests::to_string(T / n)},
                                           {"Output/Directory", dir},
                                           {"Output/Interval", "0"}});

      const auto rows      = perideal_tests::read_csv(dir + "/probes.csv");
      double     max_error = 0, vm_ref = 0, vm_dev = 0, sxz_45 = 0;
      for (const double deg : {0., 30., 45., 60., 90.})
        {
          const double t   = 1.5 * T + deg / 90. * T;
          const auto  *row = &rows[0];
          for (const auto &r : rows)
            if (std::abs(r.at("time") - t) < std::abs(row->at("time") - t))
              row = &r;
          // The imposed angle at the output time nearest to the nominal
          // one (with 10 steps per 90 degrees, 30 degrees falls between
          // steps).
          const double th =
            std::min(std::max(row->at("time") - 1.5 * T, 0.), T) / T * M_PI / 2;
          const double c = std::cos(th), s = std::sin(th);
          // R = [[c, 0, -s], [0, 1, 0], [s, 0, c]] (x rotates towards z).
          const double expected[4] = {c * c * a + s * s * b,
                                      b,
                                      s * s * a + c * c * b,
                                      c * s * (a - b)};
          const char  *name[4]     = {"sigma_xx",
                                      "sigma_yy",
                                      "sigma_zz",
                                      "sigma_xz"};
          for (unsigned int k = 0; k < 4; ++k)
            {
              const double value = row->at(name[k]);
              const double err =
                std::abs(value - expected[k]) /
                (std::abs(expected[k]) > 1e6 ? std::abs(expected[k]) : a);
              max_error = std::max(max_error, err);
            }
          if (deg == 45.)
            sxz_45 = row->at("sigma_xz");
        }
      for (const auto &r : rows)
        if (r.at("time") >= 1.5 * T - 1e-15)
          {
            if (vm_ref == 0)
              vm_ref = r.at("von_mises");
            vm_dev =
              std::max(vm_dev, std::abs(r.at("von_mises") - vm_ref) / vm_ref);
          }
      std::cout << n << " steps per 90 degrees: max relative error "
                << max_error << ", sigma_xz(45) = " << sxz_45 / 1e6
                << " MPa, von Mises variation " << vm_dev << std::endl;
      const std::string tag =
        " (" + std::to_string(n) + " steps per 90 degrees)";
      perideal_tests::check(code == 0, "run completes" + tag);
      perideal_tests::check(
        max_error < 5e-3,
        "stresses at 0, 30, 45, 60, 90 degrees within 0.5%" + tag,
        std::to_string(max_error));
      perideal_tests::check(std::abs(sxz_45 - 76.9e6) < 5e-3 * 76.9e6,
                            "sigma_xz = 76.9 MPa at 45 degrees" + tag);
      perideal_tests::check(vm_dev < 5e-3,
                            "von Mises constant to 0.5%" + tag,
                            std::to_string(vm_dev));
    }
}
