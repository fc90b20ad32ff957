#ifndef perideal_pd_influence_function_h
#define perideal_pd_influence_function_h

#include <string>

namespace perideal
{
  namespace PD
  {
    /**
     * Influence function w(|xi|) weighting the bonds of a family. The paper
     * uses the constant 1.
     */
    class InfluenceFunction
    {
    public:
      /** "constant", "conical" (1 - r/delta), "inverse distance" (delta/r)
       * or "gaussian" (exp(-(2r/delta)^2)). */
      InfluenceFunction(const std::string &name    = "constant",
                        const double       horizon = 1);

      double
      operator()(const double r) const;

      /** Whether w is 1 for every r (the constant function). */
      bool
      is_constant() const
      {
        return kind == Kind::constant;
      }

      /** Names accepted by the constructor, '|'-separated. */
      static std::string
      names();

    private:
      enum class Kind
      {
        constant,
        conical,
        inverse_distance,
        gaussian
      } kind;
      double horizon;
    };
  } // namespace PD
} // namespace perideal

#endif
