#pragma once
// H_JL of Sect. IV: a quadratic penalty inside a band q_th from each joint limit.
#include "control/costs/cost_value.hpp"
#include "control/parameters/parameter.hpp"
#include "control/robot/joint_limits.hpp"

namespace isc {

struct JointLimitCostParameters {
  double k_JL = 1.0;                               ///< scaling factor k_JL (1/rad^2)
  JointVector q_th = JointVector::Constant(0.3);   ///< activation band q_th per joint (rad), > 0

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<JointLimitCostParameters> parameters();
  /// Empty when valid, else "<key>: why".
  std::string validate() const;
};

/// H_JL(q) = k_JL Σ h_i(q_i) with h_i = (q_i − (q_i,max − q_th,i))² above the upper
/// band edge, (q_i,min + q_th,i − q_i)² below the lower one, 0 between (Sect. IV).
/// The square makes h_i C¹ at the band edges, so the corrector's gradient never jumps.
/// q_i,min/max are the hard mechanical limits, as in the paper.
class JointLimitCost {
 public:
  /// Throws std::invalid_argument naming "k_JL" or "q_th" (non-finite, q_th <= 0, or a
  /// band wider than half the joint range, which would make the two bands overlap).
  JointLimitCost(const JointLimits& limits, const JointLimitCostParameters& parameters);

  CostValue evaluate(const JointVector& q) const noexcept;

  const JointLimitCostParameters& parameters() const noexcept { return p_; }

 private:
  JointVector upper_edge_;  ///< q_max − q_th (rad)
  JointVector lower_edge_;  ///< q_min + q_th (rad)
  JointLimitCostParameters p_;
};

}  // namespace isc
