#include <perideal/fem/fe_output.h>
#include <perideal/io/csv_file.h>

#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace perideal
{
  namespace FEM
  {
    namespace
    {
      /** Cauchy stress components and von Mises stress from grad u. */
      class StressPostprocessor : public dealii::DataPostprocessor<3>
      {
      public:
        explicit StressPostprocessor(const ElasticLaw &law)
          : law(law)
        {}

        void
        evaluate_vector_field(
          const dealii::DataPostprocessorInputs::Vector<3> &inputs,
          std::vector<dealii::Vector<double>> &computed) const override
        {
          for (unsigned int q = 0; q < computed.size(); ++q)
            {
              dealii::Tensor<2, 3> H;
              for (unsigned int c = 0; c < 3; ++c)
                H[c] = inputs.solution_gradients[q][c];
              const dealii::SymmetricTensor<2, 3> s = law.cauchy_stress(H);
              const unsigned int                  pairs[6][2] = {
                                 {0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
              for (unsigned int k = 0; k < 6; ++k)
                computed[q](k) = s[pairs[k][0]][pairs[k][1]];
              const dealii::SymmetricTensor<2, 3> dev = dealii::deviator(s);
              computed[q](6) = std::sqrt(1.5 * (dev * dev));
            }
        }

        std::vector<std::string>
        get_names() const override
        {
          return {"stress_xx",
                  "stress_yy",
                  "stress_zz",
                  "stress_xy",
                  "stress_xz",
                  "stress_yz",
                  "von_mises"};
        }

        dealii::UpdateFlags
        get_needed_update_flags() const override
        {
          return dealii::update_gradients;
        }

      private:
        const ElasticLaw &law;
      };
    } // namespace



    FieldOutput::FieldOutput(const std::string &directory,
                             const std::string &base_name,
                             const bool         vtu,
                             const bool         hdf5)
      : directory(directory)
      , base_name(base_name)
      , vtu(vtu)
      , hdf5(hdf5)
    {}



    void
    FieldOutput::write(const dealii::Mapping<3>    &mapping,
                       const dealii::DoFHandler<3> &dof_handler,
                       const ElasticLaw            &law,
                       const VectorType            &u,
                       const VectorType            &v,
                       const double                 time)
    {
      const MPI_Comm comm = dof_handler.get_communicator();
      const bool     root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
      const std::vector<
        dealii::DataComponentInterpretation::DataComponentInterpretation>
        vector_kind(
          3, dealii::DataComponentInterpretation::component_is_part_of_vector);
      StressPostprocessor stress(law);

      dealii::DataOut<3> data_out;
      data_out.attach_dof_handler(dof_handler);
      data_out.add_data_vector(u,
                               std::vector<std::string>(3, "displacement"),
                               dealii::DataOut<3>::type_dof_data,
                               vector_kind);
      data_out.add_data_vector(v,
                               std::vector<std::string>(3, "velocity"),
                               dealii::DataOut<3>::type_dof_data,
                               vector_kind);
      data_out.add_data_vector(u, stress);
      dealii::Vector<float> subdomain(
        dof_handler.get_triangulation().n_active_cells());
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          subdomain(cell->active_cell_index()) = cell->subdomain_id();
      data_out.add_data_vector(subdomain, "subdomain");
      data_out.build_patches(mapping, dof_handler.get_fe().degree);

      std::ostringstream number;
      number << std::setw(5) << std::setfill('0') << frame;
      // Every file is written under a temporary name (collectively, one
      // file per frame) and renamed by rank 0 once complete.
      auto publish = [&](const std::string &name) {
        MPI_Barrier(comm);
        if (root && std::rename((directory + "/" + name + ".tmp").c_str(),
                                (directory + "/" + name).c_str()) != 0)
          throw std::runtime_error("cannot rename '" + directory + "/" + name +
                                   ".tmp'");
      };
      if (vtu)
        {
          const std::string name = base_name + "-" + number.str() + ".vtu";
          data_out.write_vtu_in_parallel(directory + "/" + name + ".tmp", comm);
          publish(name);
          vtu_series.emplace_back(time, name);
          if (root)
            {
              std::ostringstream pvd;
              dealii::DataOutBase::write_pvd_record(pvd, vtu_series);
              IO::write_file_atomically(directory + "/" + base_name + ".pvd",
                                        pvd.str());
            }
        }
      if (hdf5)
        {
          const std::string h5 = base_name + "-" + number.str() + ".h5";
          dealii::DataOutBase::DataOutFilter filter(
            dealii::DataOutBase::DataOutFilterFlags(true, true));
          data_out.write_filtered_data(filter);
          data_out.write_hdf5_parallel(filter,
                                       directory + "/" + h5 + ".tmp",
                                       comm);
          publish(h5);
          xdmf_series.push_back(
            data_out.create_xdmf_entry(filter, h5, time, comm));
          // write_xdmf_file writes on rank 0 only.
          const std::string xdmf = base_name + ".xdmf";
          data_out.write_xdmf_file(xdmf_series,
                                   directory + "/" + xdmf + ".tmp",
                                   comm);
          publish(xdmf);
        }
      ++frame;
    }
  } // namespace FEM
} // namespace perideal
