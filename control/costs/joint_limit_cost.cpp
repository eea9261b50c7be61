#include "control/costs/joint_limit_cost.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace isc {

ParameterList<JointLimitCostParameters> JointLimitCostParameters::parameters() {
  using P = JointLimitCostParameters;
  static constexpr Parameter<P> kList[] = {
      {"weight", &P::k_JL, "1/rad²", Interval::closed(0.0, 1e9), 1.0, "k_JL"},
      {"band_deg", &P::q_th, "°", Interval::closed(0.01, 90.0), std::numbers::pi / 180.0,
       "q_th per joint: the cost acts within this band of a limit (at most half the joint's range)"},
  };
  return kList;
}

std::string JointLimitCostParameters::validate() const { return checkRanges(*this, parameters()); }

JointLimitCost::JointLimitCost(const JointLimits& limits, const JointLimitCostParameters& parameters)
    : p_(parameters) {
  if (const std::string why = p_.validate(); !why.empty()) throw std::invalid_argument(why);
  for (int i = 0; i < 6; ++i) {
    const double range = limits.upper[i] - limits.lower[i];
    const double th = p_.q_th[i];
    if (2.0 * th > range) {
      throw std::invalid_argument("band_deg[" + std::to_string(i) + "]: must be at most half the joint's range");
    }
    upper_edge_[i] = limits.upper[i] - th;
    lower_edge_[i] = limits.lower[i] + th;
  }
}

CostValue JointLimitCost::evaluate(const JointVector& q) const noexcept {
  CostValue c;
  // Signed penetration into the band (rad), whose sign is the gradient's: at most one of
  // the two terms is non-zero since lower_edge < upper_edge. Written as min/max rather than
  // branches, which mispredict on a trajectory that crosses a band edge.
  const JointVector e = (q - upper_edge_).cwiseMax(0.0) + (q - lower_edge_).cwiseMin(0.0);
  c.H = p_.k_JL * e.squaredNorm();
  c.gradient = (2.0 * p_.k_JL) * e;
  return c;
}

}  // namespace isc
