#include "control/trajectory/trajectory_editor.hpp"

#include <cmath>

#include "control/math/so3.hpp"

namespace isc {

EditStatus TrajectoryEditor::apply(Trajectory& trajectory, double uNow, const Vec3& lambda,
                                   const ControlPointTwists& autonomous, double dt) const noexcept {
  if (!std::isfinite(dt) || !lambda.allFinite()) return EditStatus::kNonFiniteInput;
  if (dt <= 0.0) return EditStatus::kInvalidStep;
  const int count = trajectory.controlPointCount() < count_ ? trajectory.controlPointCount() : count_;
  const int j = trajectory.span(uNow);
  // Check before touching anything, so a bad input never leaves a half-edited trajectory.
  for (int i = j + 1; i < count; ++i) {
    const ControlPointTwist& a = autonomous[static_cast<std::size_t>(i)];
    if (!a.linear.allFinite() || !a.angular.allFinite()) return EditStatus::kNonFiniteInput;
  }
  if (j + 1 >= count) return EditStatus::kNothingToEdit;
  for (int i = j + 1; i < count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const ControlPointTwist& a = autonomous[k];
    const Vec3& x = trajectory.position().controlPoint(i);
    const ControlPointTwist h = operatorTwist(x, gains_[k], lambda);
    trajectory.setPosition(i, x + (h.linear + a.linear) * dt);
    const Quat& p = trajectory.orientation().controlPoint(i);
    trajectory.setOrientation(i, so3Exp(h.angular * dt) * (so3Exp(a.angular * dt) * p));
  }
  return EditStatus::kApplied;
}

}  // namespace isc
