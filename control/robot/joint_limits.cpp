#include "control/robot/joint_limits.hpp"

#include <limits>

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

bool JointLimits::wrapNearest(const JointVector& reference, JointVector& angle) const noexcept {
  using Array6 = Eigen::Array<double, 6, 1>;
  constexpr double kTwoPi = 6.283185307179586476925;
  const Array6 x = angle.array();
  // Any integer near x / 2pi will do: the three candidates around it cover the range.
  const Array6 a = x - kTwoPi * (x * (1.0 / kTwoPi)).rint();
  const Array6 lo = lower.array();
  const Array6 hi = upper.array();
  const Array6 ref = reference.array();
  Array6 best = a;
  Array6 bestDistance = Array6::Constant(std::numeric_limits<double>::infinity());
  for (const double shift : {0.0, -kTwoPi, kTwoPi}) {
    const Array6 candidate = a + shift;
    const Array6 distance = (candidate - ref).abs();
    const auto better = (candidate >= lo) && (candidate <= hi) && (distance < bestDistance);
    best = better.select(candidate, best);
    bestDistance = better.select(distance, bestDistance);
  }
  if (!(bestDistance < std::numeric_limits<double>::infinity()).all()) return false;
  angle = best.matrix();
  return true;
}

}  // namespace isc
