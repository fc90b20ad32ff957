#ifndef perideal_pd_pd_parameters_h
#define perideal_pd_pd_parameters_h

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace perideal
{
  namespace PD
  {
    /** The subsection "Peridynamics": horizon, influence, stabilisation. */
    struct PDParameters
    {
      static void
      declare_parameters(dealii::ParameterHandler &prm);
      void
      parse_parameters(dealii::ParameterHandler &prm);

      /** Absolute horizon [m]; 0 means Horizon factor times the spacing. */
      double horizon = 0;
      /** m in delta = m dx. */
      double      horizon_factor     = 3.015;
      std::string influence_function = "constant";
      /**
       * Dimensionless coefficient C_s of the zero-energy-mode control
       * T += mu w C_s (c / delta) (Y - F xi), c = 18 K / (pi delta^4).
       */
      double stabilization_coefficient = 0.05;
      /**
       * A node whose shape tensor is singular or has a condition number
       * above this bound is detached (after bond breaking) or rejected (at
       * start-up).
       */
      double max_shape_tensor_condition = 1e4;

      /** The horizon for lattice spacing @p dx. */
      double
      horizon_for_spacing(const double dx) const
      {
        return horizon > 0 ? horizon : horizon_factor * dx;
      }
    };
  } // namespace PD
} // namespace perideal

#endif
