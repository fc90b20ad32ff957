#ifndef perideal_io_run_parameters_h
#define perideal_io_run_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace perideal
{
  namespace IO
  {
    /**
     * What to run and for how long, and where results go: the subsections
     * "Simulation" and "Output".
     */
    struct RunParameters
    {
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** "pd" (peridynamics everywhere) or "fem" (finite elements). */
      std::string model = "pd";
      /** End time [s]. */
      double end_time = 0;
      /** Time step [s]; 0 means safety factor times the stable estimate. */
      double time_step = 0;
      /** Fraction of the stable step used when Time step = 0. */
      double time_step_safety_factor = 0.5;

      std::string output_directory = "output";
      /** Simulated time between output steps [s]; 0 means every step. */
      double output_interval = 0;
      /** Simulated time between field outputs [s]; 0: every output step. */
      double field_output_interval = 0;
      /** Steps between progress lines on screen; 0 switches them off. */
      unsigned int progress_interval    = 100;
      bool         print_timing_summary = true;
      bool         write_vtu            = true;
      bool         write_hdf5           = true;
    };
  } // namespace IO
} // namespace perideal

#endif
