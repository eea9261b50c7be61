#include "control/robot/joint_limits.hpp"

#include <cmath>
#include <numbers>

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

bool JointLimits::wrapNearest(int joint, double reference, double& angle) const noexcept {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  bool found = false;
  double best = angle;
  double bestDistance = 0.0;
  for (const double shift : {0.0, -kTwoPi, kTwoPi}) {
    const double candidate = angle + shift;
    if (candidate < lower[joint] || candidate > upper[joint]) continue;
    const double distance = std::fabs(candidate - reference);
    if (!found || distance < bestDistance) {
      found = true;
      best = candidate;
      bestDistance = distance;
    }
  }
  if (found) angle = best;
  return found;
}

}  // namespace isc
