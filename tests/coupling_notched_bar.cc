// The coupled notched bar, prm/coupled_notched_bar.prm (peridynamics in
// |x| <= 20.5 mm, Q1 finite elements elsewhere), against the all-PD bar at
// 0.35 L (prm/notched_bar_low_rate.prm), whose figures tests/pd_notched_bar
// checks and doc/notched_bar.md records: first broken bonds at 5.1 us
// within 1.3 mm of the notch tips, the ends apart from 15.75 us (checked
// every 5 steps), exactly two fragments at 25 us, no damage beyond
// |x| = 25.4 mm at 15 us. Issue 10: first break and separation within 5%
// of those times, the first bonds within two spacings of a tip, broken
// bonds only between unslaved nodes of the PD zone and only near the notch
// plane, two fragments at 25 us with one end in each.

#include "coupling_notched_common.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 2);
  perideal_tests::initlog();
  const auto r = perideal_tests::run_coupled_notched("coupled_notched_bar.prm",
                                                     500,
                                                     0.04,
                                                     300);
  perideal_tests::check_against_all_pd(r, 5.1e-6, 1.575e-5, 0.0254);
}
