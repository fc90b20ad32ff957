#include <perideal/fem/field_data.h>

#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/numerics/data_postprocessor.h>

#include <cmath>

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

      /** What the patches are built from, alive as long as the DataOut
       * that points to it (a base, so it is destroyed after it). */
      struct FieldSources
      {
        explicit FieldSources(const ElasticLaw &law, const unsigned int n)
          : stress(law)
          , subdomain(n)
          , alpha(n)
        {}
        StressPostprocessor   stress;
        dealii::Vector<float> subdomain;
        /** The coupling's alpha at the cell centre. */
        dealii::Vector<float> alpha;
      };

      class FieldData : private FieldSources, public dealii::DataOut<3>
      {
      public:
        FieldData(const ElasticLaw &law, const unsigned int n_cells)
          : FieldSources(law, n_cells)
        {}
        using FieldSources::alpha;
        using FieldSources::stress;
        using FieldSources::subdomain;
      };
    } // namespace



    std::unique_ptr<dealii::DataOut<3>>
    build_field_data(const dealii::Mapping<3>    &mapping,
                     const dealii::DoFHandler<3> &dof_handler,
                     const ElasticLaw            &law,
                     const VectorType            &u,
                     const VectorType            &v,
                     const WeightFunction        &weight)
    {
      const std::vector<
        dealii::DataComponentInterpretation::DataComponentInterpretation>
        vector_kind(
          3, dealii::DataComponentInterpretation::component_is_part_of_vector);
      auto data_out = std::make_unique<FieldData>(
        law, dof_handler.get_triangulation().n_active_cells());
      data_out->attach_dof_handler(dof_handler);
      data_out->add_data_vector(u,
                                std::vector<std::string>(3, "displacement"),
                                dealii::DataOut<3>::type_dof_data,
                                vector_kind);
      data_out->add_data_vector(v,
                                std::vector<std::string>(3, "velocity"),
                                dealii::DataOut<3>::type_dof_data,
                                vector_kind);
      data_out->add_data_vector(u, data_out->stress);
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          data_out->subdomain(cell->active_cell_index()) = cell->subdomain_id();
      data_out->add_data_vector(data_out->subdomain, "subdomain");
      if (weight)
        {
          for (const auto &cell : dof_handler.active_cell_iterators())
            if (cell->is_locally_owned())
              data_out->alpha(cell->active_cell_index()) =
                1. - weight(cell->center());
          data_out->add_data_vector(data_out->alpha, "alpha");
        }
      data_out->build_patches(mapping, dof_handler.get_fe().degree);
      return std::unique_ptr<dealii::DataOut<3>>(data_out.release());
    }
  } // namespace FEM
} // namespace perideal
