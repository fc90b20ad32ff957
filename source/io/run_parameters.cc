#include <perideal/io/input_error.h>
#include <perideal/io/run_parameters.h>

namespace perideal
{
  namespace IO
  {
    void
    RunParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      prm.enter_subsection("Simulation");
      prm.declare_entry("Model",
                        "pd",
                        Selection("pd|fem"),
                        "pd: the whole body is peridynamic (correspondence "
                        "model); fem: the whole body is finite elements.");
      prm.declare_entry("End time", "1e-6", Double(), "End time [s], > 0.");
      prm.declare_entry("Time step",
                        "0",
                        Double(),
                        "Time step [s]. 0 chooses Time step safety factor "
                        "times the stable estimate printed at start-up; a "
                        "negative value is an error.");
      prm.declare_entry("Time step safety factor",
                        "0.5",
                        Double(),
                        "Fraction (0, 1] of the stable step used when Time "
                        "step = 0.");
      prm.leave_subsection();

      prm.enter_subsection("Output");
      prm.declare_entry("Directory",
                        "output",
                        Anything(),
                        "Directory for all results; created if missing. It "
                        "receives a copy of the input file as read.");
      prm.declare_entry("Interval",
                        "0",
                        Double(0),
                        "Simulated time between output steps [s] (probes, "
                        "statistics, fields). 0: every step.");
      prm.declare_entry("Field interval",
                        "0",
                        Double(0),
                        "Simulated time between field outputs [s]; fields "
                        "are written at the first output step at or after "
                        "each multiple. 0: at every output step.");
      prm.declare_entry("Progress interval",
                        "100",
                        Integer(0),
                        "Steps between progress lines on screen; 0: none.");
      prm.declare_entry("Print timing summary",
                        "true",
                        Bool(),
                        "Print the TimerOutput summary at the end.");
      prm.declare_entry("Field formats",
                        "vtu, hdf5",
                        MultipleSelection("vtu|hdf5|none"),
                        "Field output: vtu (VTU files and a PVD series), "
                        "hdf5 (HDF5 files and an XDMF series), or none.");
      prm.leave_subsection();
    }



    void
    RunParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Simulation");
      model                   = prm.get("Model");
      end_time                = prm.get_double("End time");
      time_step               = prm.get_double("Time step");
      time_step_safety_factor = prm.get_double("Time step safety factor");
      prm.leave_subsection();
      require(end_time > 0, "Simulation/End time", "must be positive");
      require(time_step >= 0,
              "Simulation/Time step",
              "must be positive, or 0 for the automatic choice");
      require(time_step_safety_factor > 0 && time_step_safety_factor <= 1,
              "Simulation/Time step safety factor",
              "must lie in (0, 1]");

      prm.enter_subsection("Output");
      output_directory          = prm.get("Directory");
      output_interval           = prm.get_double("Interval");
      field_output_interval     = prm.get_double("Field interval");
      progress_interval         = prm.get_integer("Progress interval");
      print_timing_summary      = prm.get_bool("Print timing summary");
      const std::string formats = prm.get("Field formats");
      write_vtu                 = formats.find("vtu") != std::string::npos;
      write_hdf5                = formats.find("hdf5") != std::string::npos;
      prm.leave_subsection();
      require(!output_directory.empty(),
              "Output/Directory",
              "must not be empty");
    }
  } // namespace IO
} // namespace perideal
