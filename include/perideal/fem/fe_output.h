#ifndef perideal_fem_fe_output_h
#define perideal_fem_fe_output_h

#include <perideal/fem/internal_force.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>

#include <string>
#include <utility>
#include <vector>

namespace perideal
{
  namespace FEM
  {
    /**
     * Field output of the finite element side through deal.II's DataOut:
     * displacement, velocity, Cauchy stress and von Mises stress, as VTU
     * pieces with a PVTU record per frame and a PVD series, and/or as one
     * HDF5 file per frame with an XDMF series. The series files are written
     * by rank 0 under a temporary name and renamed, so a reader never sees
     * a half-written series.
     */
    class FieldOutput
    {
    public:
      FieldOutput(const std::string &directory,
                  const std::string &base_name,
                  const bool         vtu,
                  const bool         hdf5);

      /** Write one frame (collective). @p u, @p v with ghost values. */
      void
      write(const dealii::Mapping<3>    &mapping,
            const dealii::DoFHandler<3> &dof_handler,
            const ElasticLaw            &law,
            const VectorType            &u,
            const VectorType            &v,
            const double                 time);

    private:
      std::string                                 directory, base_name;
      bool                                        vtu, hdf5;
      unsigned int                                frame = 0;
      std::vector<std::pair<double, std::string>> vtu_series;
      std::vector<dealii::XDMFEntry>              xdmf_series;
    };
  } // namespace FEM
} // namespace perideal

#endif
