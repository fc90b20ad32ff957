#include <perideal/base/input_error.h>
#include <perideal/io/output_parameters.h>

#include <algorithm>

namespace perideal
{
  namespace IO
  {
    void
    OutputParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using namespace dealii::Patterns;
      const OutputParameters defaults;
      prm.enter_subsection("Output");
      prm.declare_entry("Directory",
                        defaults.directory,
                        Anything(),
                        "Directory for all results; created if missing. It "
                        "receives a copy of the input file as read.");
      prm.declare_entry("Print timing summary",
                        defaults.print_timing_summary ? "true" : "false",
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
    OutputParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Output");
      directory                 = prm.get("Directory");
      print_timing_summary      = prm.get_bool("Print timing summary");
      const std::string formats = prm.get("Field formats");
      write_vtu                 = formats.find("vtu") != std::string::npos;
      write_hdf5                = formats.find("hdf5") != std::string::npos;
      prm.leave_subsection();
      require(formats.find("none") == std::string::npos ||
                (!write_vtu && !write_hdf5),
              "Output/Field formats",
              "'" + formats + "': none excludes vtu and hdf5");
      require(!directory.empty(), "Output/Directory", "must not be empty");
      // A newline (possible in JSON or XML input) or another control
      // character would make a directory that the written parameters.prm
      // cannot name.
      require(std::none_of(directory.begin(),
                           directory.end(),
                           [](const unsigned char c) {
                             return c < 0x20 || c == 0x7f;
                           }),
              "Output/Directory",
              "must not hold a control character (a newline or tab)");
    }
  } // namespace IO
} // namespace perideal
