// Wave transmission through the coupling (issue 10). A slender bar (4 x 4
// lattice cells of dx = 1 mm across, every node and dof held laterally:
// uniaxial strain) is finite elements (Q1, h = dx) but for a PD zone of
// 10 dx with its overlaps and ghost layers. A smooth longitudinal pulse,
// u = A (1 - cos(2 pi s)) / 2 on s = (x - x_s) / lambda in [0, 1] with
// v = -c u' (right-going, c = sqrt((lambda + 2 mu) / rho)), starts in the
// left finite element part and crosses the zone. When all of it has passed
// and what the coupled band reflected has come back into the left finite
// element part x < x_L (where the band begins), the energy there,
// sum of m v^2 / 2 - u f / 2 over its dofs (f the internal force: the dof's
// share of u^T K u / 2), is the reflected energy. The same scene all
// finite elements gives the mesh's own dispersive tail, which is taken
// off; the result is relative to the pulse energy at t = 0.
// Acceptance: at the default overlap (4 horizons) at most 1% for a
// wavelength of 10 horizons and 0.1% for 20; 5 ... 40 horizons and
// overlaps of 1, 2, 4 horizons are printed.

#include <perideal/app/simulation.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>

#include "tests.h"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

using namespace dealii;
using namespace perideal;

namespace
{
  const double dx = 1e-3, delta = 3.015 * dx, dt = 5e-8;

  /** Energy in x < x_L after the pulse crossed, relative to the pulse's. */
  double
  reflected_energy(const double wavelengths,
                   const double overlap,
                   const bool   coupled)
  {
    const double lambda = wavelengths * delta;
    const double band = (overlap + 1) * delta, zone = 10 * dx;
    const double x_s = 5 * dx;
    // Room for what reflects first to stay inside x < x_L, and for the
    // transmitted pulse not to come back from the right end.
    const double x_L =
      std::ceil((x_s + 2 * lambda + 2 * (2 * band + zone) + 5 * dx) / dx) * dx;
    const double z_lo = std::ceil((x_L + band) / dx) * dx, z_hi = z_lo + zone;
    const double x_R = z_hi + band;
    const double length =
      std::ceil((x_R + (x_R - x_L) + lambda + 5 * dx) / dx) * dx;
    const unsigned int n = static_cast<unsigned int>(std::round(length / dx));

    const double E = 69e9, nu = 0.33, rho = 2710;
    const double c = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho);
    const double A = 1e-6, k = 2 * M_PI / lambda;
    std::ostringstream text;
    text
      << std::setprecision(12)
      << "subsection Simulation\n set Model = " << (coupled ? "coupled" : "fem")
      << "\nend\nsubsection Geometry\n set Box lower corner = 0, 0, 0\n"
      << " set Box upper corner = " << length << ", " << 4 * dx << ", "
      << 4 * dx << "\n set Subdivisions = " << n << ", 4, 4\nend\n"
      << "subsection Coupling\n set PD zone = " << z_lo << ", -1, -1, " << z_hi
      << ", 1, 1\n set Overlap width = " << overlap
      << "\n set FE subdivisions = " << n << ", 4, 4\nend\n"
      << "subsection Material\n set Model = elastic\nend\n"
      << "subsection Finite elements\n set Polynomial degree = 1\nend\n"
      << "subsection Peridynamics\n set Horizon factor = 3.015\nend\n"
      << "subsection Initial conditions\n"
      << " set Function constants = A=" << A << ", k=" << k << ", xs=" << x_s
      << ", xe=" << x_s + lambda << ", c=" << c << "\n"
      << " set Displacement = A*0.5*(1-cos(k*(x-xs)))*(x>xs)*(x<xe); 0; 0\n"
      << " set Velocity = -c*A*0.5*k*sin(k*(x-xs))*(x>xs)*(x<xe); 0; 0\nend\n"
      << "subsection Boundary condition 1\n set Type = displacement\n"
      << " set Region = all\n set Components = y, z\n set Function = 0; 0; 0\nend\n";
    ParameterHandler prm;
    perideal_tests::parse_from_string(prm, text.str());
    std::ostringstream sink;
    TimerOutput        timer(sink, TimerOutput::never, TimerOutput::wall_times);
    App::Simulation    sim(prm, timer);
    auto              &integrator = sim.get_integrator();
    integrator.initialize(dt);
    const IO::StatisticsRow start = sim.statistics_row(0, 0, dt, 0);
    const double            e0    = start.kinetic_energy + start.strain_energy;
    const double            T     = ((x_R - x_s) + (x_R - x_L) + 5 * dx) / c;
    const unsigned int n_steps = static_cast<unsigned int>(std::ceil(T / dt));
    for (unsigned int s = 1; s <= n_steps; ++s)
      integrator.advance((s - 1) * dt, dt);

    auto                                       &fe = *sim.fe_region();
    std::map<types::global_dof_index, Point<3>> support;
    DoFTools::map_dofs_to_support_points(fe.get_mapping(),
                                         fe.get_dof_handler(),
                                         support);
    const auto  st          = fe.state();
    const auto &partitioner = fe.get_displacement().get_partitioner();
    double      e           = 0;
    for (unsigned int l = 0; l < st.n; ++l)
      if (support[partitioner->local_to_global(l)][0] < x_L)
        e += 0.5 * st.mass[l] * st.velocity[l] * st.velocity[l] -
             0.5 * st.displacement[l] * st.force[l];
    return e / e0;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 2);
  perideal_tests::initlog();
  std::map<std::pair<double, double>, double> reflected;
  for (const double w : {5., 10., 20., 40.})
    {
      const double fe_only = reflected_energy(w, 4, false);
      for (const double o : {1., 2., 4.})
        {
          reflected[{w, o}] = reflected_energy(w, o, true) - fe_only;
          std::cout << "wavelength " << w << " horizons, overlap " << o
                    << " horizons: reflected energy " << std::setprecision(3)
                    << 100 * reflected[{w, o}] << "% of the pulse (all-FE tail "
                    << 100 * fe_only << "% taken off)" << std::endl;
        }
    }
  perideal_tests::check(
    std::abs(reflected[{10., 4.}]) <= 1e-2,
    "wavelength 10 horizons, overlap 4: at most 1% reflected");
  perideal_tests::check(
    std::abs(reflected[{20., 4.}]) <= 1e-3,
    "wavelength 20 horizons, overlap 4: at most 0.1% reflected");
}
