#ifndef perideal_time_integration_energy_check_h
#define perideal_time_integration_energy_check_h

#include <limits>
#include <vector>

namespace perideal
{
  namespace TimeIntegration
  {
    /** The energy bookkeeping of all regions at one step (sums over all
     * processes). */
    struct EnergyBalance
    {
      /** Kinetic energy of the central difference scheme, 1/2 m v^{n-1/2}
       * v^{n+1/2}: the one the scheme conserves with the strain energy. */
      double kinetic = 0;
      double strain  = 0;
      /** Work of body force, applied forces and reactions so far. */
      double external_work = 0;

      /** Kinetic plus strain energy minus external work: constant for a
       * stable elastic run, falling where bonds break. */
      double
      total() const
      {
        return kinetic + strain - external_work;
      }
    };



    /**
     * The early warning for an unstable step. In a stable run the balance
     * EnergyBalance::total() keeps its initial value to round-off and the
     * time discretisation's O(dt^2) wobble (plastic work is part of the
     * strain energy). Steps at which bonds break move it by a little,
     * up to 0.9% of the energy in play measured (a bar pulled apart at
     * its loaded end within five steps; upwards, which a broken bond
     * alone would not do: the forces of a node whose family changed
     * follow its new F within a step that the old forces began, a
     * mismatch not yet quantified). An unstable
     * step makes it grow without bound, by orders of magnitude within a
     * few steps. The check therefore watches the growth above the lowest
     * value so far against the energy in play (the largest |kinetic| +
     * strain + |external work| so far, and at least a floor below which
     * motion is round-off), with a tolerance well above what fracture
     * gives.
     */
    class EnergyCheck
    {
    public:
      /** Steps between the exact balances besides the output steps and
       * the first step. Between them the check watches an estimate whose
       * strain energy has the control energy of the latest exact balance
       * (Region::strain_energy_estimate(); on the notched bar that energy
       * is at most 5% of the stress work); an estimate that looks like
       * growth (suspects()) is confirmed by the exact balance, a pass of
       * its own, before the run stops. The exact balance rides on the
       * force loop and costs 6% of a peridynamic step; every fifth step,
       * 1.5%. Growth in the control energy alone shows at the next exact
       * balance, at most four steps late (doc/performance.md). */
      static constexpr unsigned int exact_interval = 5;

      /** @p tolerance: the growth, as a fraction of the energy in play,
       * that counts as unstable; 0 switches the check off. The energy in
       * play is taken as at least @p minimum_scale [J]. */
      EnergyCheck(const double tolerance, const double minimum_scale);

      /** The floor of the energy in play for bodies of total masses
       * @p masses [kg] and wave speeds @p wave_speeds [m/s]: their kinetic
       * energy at a millionth of the wave speed, a motion that no
       * instability stays below for long and round-off stays far below. */
      static double
      minimum_scale(const std::vector<double> &masses,
                    const std::vector<double> &wave_speeds);

      /** Record the balance of a step; true if the growth exceeds the
       * tolerance. */
      bool
      exceeded(const EnergyBalance &balance);

      /** Whether @p estimate, a balance whose strain energy is partly that
       * of an earlier step, may exceed the tolerance: its growth above the
       * lowest recorded balance passes half the tolerance, or it is not
       * finite. Records nothing: the exact balance of the step decides. */
      bool
      suspects(const EnergyBalance &estimate) const;

      /** Growth above the lowest balance, as a fraction of the energy in
       * play, at the latest step. */
      double
      relative_growth() const;

      bool
      active() const
      {
        return tolerance > 0;
      }

      /** What the check has seen so far (for a checkpoint). */
      struct History
      {
        double lowest = std::numeric_limits<double>::max();
        double scale  = 0;
        double growth = 0;
      };
      History
      get_history() const
      {
        return {lowest, scale, growth};
      }
      void
      set_history(const History &h)
      {
        lowest = h.lowest;
        scale  = h.scale;
        growth = h.growth;
      }

    private:
      double tolerance;
      double lowest = std::numeric_limits<double>::max();
      double scale  = 0;
      double growth = 0;
    };
  } // namespace TimeIntegration
} // namespace perideal

#endif
