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
  for (int i = 0; i < 6; ++i) {
    double e = 0.0;  // signed penetration into the band (rad); its sign is the gradient's
    if (q[i] >= upper_edge_[i]) {
      e = q[i] - upper_edge_[i];
    } else if (q[i] <= lower_edge_[i]) {
      e = q[i] - lower_edge_[i];
    }
    c.H += e * e;
    c.gradient[i] = 2.0 * p_.k_JL * e;
  }
  c.H *= p_.k_JL;
  return c;
}

}  // namespace isc
