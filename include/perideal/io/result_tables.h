#ifndef perideal_io_result_tables_h
#define perideal_io_result_tables_h

#include <perideal/io/csv_file.h>

#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace perideal
{
  namespace IO
  {
    /** What a probe reports at one output time (SI units, global frame). */
    struct ProbeSample
    {
      /** Reference position of the node (PD) or the requested point (FE). */
      dealii::Point<3>              position;
      dealii::Tensor<1, 3>          displacement;
      dealii::Tensor<1, 3>          velocity;
      dealii::SymmetricTensor<2, 3> stress; ///< Cauchy stress
      dealii::SymmetricTensor<2, 3> strain; ///< Lagrangian (Green) strain
      double                        von_mises = 0;
      double                        damage    = 0;
    };

    /** probes.csv: one row per probe and output time. */
    class ProbeTable
    {
    public:
      void
      open(const std::string &directory);
      void
      write(const double time, const unsigned int probe, const ProbeSample &s);

    private:
      CsvFile file;
    };

    /** One row of statistics.csv. */
    struct StatisticsRow
    {
      unsigned int  step           = 0;
      double        time           = 0;
      double        time_step      = 0;
      double        kinetic_energy = 0;
      double        strain_energy  = 0;
      double        external_work  = 0;
      double        max_velocity   = 0;
      unsigned long broken_bonds   = 0;
      unsigned long damaged_nodes  = 0;
      unsigned long fragments      = 0;
      double        wall_time      = 0;
    };

    /** statistics.csv: one row per output step. */
    class StatisticsTable
    {
    public:
      void
      open(const std::string &directory);
      void
      write(const StatisticsRow &row);

    private:
      CsvFile file;
    };
  } // namespace IO
} // namespace perideal


namespace perideal
{
  namespace IO
  {
    /** Declare the subsection "Probes". */
    void
    declare_probe_parameters(dealii::ParameterHandler &prm);

    /** The probe points of the subsection "Probes". */
    std::vector<dealii::Point<3>>
    parse_probe_points(dealii::ParameterHandler &prm);
  } // namespace IO
} // namespace perideal

#endif
