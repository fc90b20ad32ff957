// prm/coupled_long_notched_bar.prm against prm/long_notched_bar.prm (all
// PD, 67,470 nodes, a 5 min run kept out of the suite): the notched bar's
// cross-section and notch in a bar four times as long, pulled at both ends
// at -+8 m/s. The all-PD figures, from
//   build/perideal prm/long_notched_bar.prm
// (statistics.csv every 1 us, fields every 20 us): first broken bond at
// 107 us, the bar in two fragments from 119 us, no damaged node beyond
// |x| = 14.1 mm at 200 us, two fragments at 200 us. Issue 10 asks the
// four statements of the coupled notched bar (see coupling_notched_bar)
// against them; the damage extent is checked at the end (200 us) against
// the all-PD 14.1 mm plus half a spacing.

#include "coupling_notched_common.h"

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 2);
  perideal_tests::initlog();
  const auto r = perideal_tests::run_coupled_notched(
    "coupled_long_notched_bar.prm", 4000, 0.06, 4000);
  perideal_tests::check_against_all_pd(r, 1.07e-4, 1.19e-4, 0.0154);
}
