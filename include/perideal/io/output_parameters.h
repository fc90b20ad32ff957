#ifndef perideal_io_output_parameters_h
#define perideal_io_output_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace perideal
{
  namespace IO
  {
    /** Where results go and in which formats: the subsection "Output"
     * (its schedule entries belong to the time loop). */
    struct OutputParameters
    {
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      std::string directory            = "output";
      bool        print_timing_summary = true;
      bool        write_vtu            = true;
      bool        write_hdf5           = true;
    };
  } // namespace IO
} // namespace perideal

#endif
