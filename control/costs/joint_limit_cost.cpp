#include "control/costs/joint_limit_cost.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace isc {

JointLimitCost::JointLimitCost(const JointLimits& limits, const JointLimitCostParameters& parameters)
    : p_(parameters) {
  if (!std::isfinite(p_.k_JL) || p_.k_JL < 0.0) throw std::invalid_argument("k_JL: must be finite and >= 0");
  for (int i = 0; i < 6; ++i) {
    const double range = limits.upper[i] - limits.lower[i];
    const double th = p_.q_th[i];
    if (!std::isfinite(th) || th <= 0.0 || 2.0 * th > range) {
      throw std::invalid_argument("q_th: joint " + std::to_string(i) +
                                  " band must be finite, > 0 and at most half the joint range");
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
