#include "control/robot/joint_limits.hpp"


namespace isc {

bool JointLimits::contains(const JointVector& q) const noexcept {
  return (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
}

bool JointLimits::containsSoft(const JointVector& q) const noexcept {
  return (q.array() >= (lower + margin).array()).all() && (q.array() <= (upper - margin).array()).all();
}

double JointLimits::minMargin(const JointVector& q) const noexcept {
  return (q - lower).cwiseMin(upper - q).minCoeff();
}

JointVector JointLimits::clampSoft(const JointVector& q) const noexcept {
  return q.cwiseMax(lower + margin).cwiseMin(upper - margin);
}

}  // namespace isc
