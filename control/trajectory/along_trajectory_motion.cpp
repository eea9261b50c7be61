#include "control/trajectory/along_trajectory_motion.hpp"

#include <algorithm>
#include <cmath>

namespace isc {

namespace {

// Below this ‖dγ/du‖ (m per unit u) the path is treated as standing still in position and only
// ω_max bounds du/dt; keeps the division finite.
constexpr double kMinPathDerivative = 1e-9;

double clampUnit(double u) noexcept {
  return !(u > 0.0) ? 0.0 : (u < 1.0 ? u : 1.0);
}

}  // namespace

AlongTrajectoryMotion::AlongTrajectoryMotion(const TrajectoryParameters& params, double u) noexcept
    : maxSpeed_(params.maxSpeed),
      maxAcceleration_(params.maxAcceleration),
      maxAngularSpeed_(params.maxAngularSpeed),
      u_(clampUnit(u)) {}

void AlongTrajectoryMotion::reset(double u) noexcept {
  u_ = clampUnit(u);
  speed_ = 0.0;
  rate_ = 0.0;
}

double AlongTrajectoryMotion::step(const Trajectory& trajectory, double lambdaU, bool correctionActive,
                                   double dt) noexcept {
  if (!(dt > 0.0) || !std::isfinite(dt)) return u_;
  if (correctionActive) {
    speed_ = 0.0;
    rate_ = 0.0;
    return u_;
  }
  const double command = std::isfinite(lambdaU) ? std::clamp(lambdaU, -1.0, 1.0) : 0.0;
  const double target = command * maxSpeed_;
  const double maxChange = maxAcceleration_ * dt;
  speed_ += std::clamp(target - speed_, -maxChange, maxChange);

  const SplineBasis basis = basisDerivatives(trajectory.position().knots(), u_);
  const double pathDerivative = trajectory.position().derivative(basis).norm();
  const double turnDerivative = trajectory.orientation().angularVelocity(cumulativeBasis(basis)).norm();
  double maxRate = maxSpeed_ / std::max(pathDerivative, kMinPathDerivative);
  if (turnDerivative * maxRate > maxAngularSpeed_) maxRate = maxAngularSpeed_ / turnDerivative;
  const double rate = std::clamp(speed_ / std::max(pathDerivative, kMinPathDerivative), -maxRate, maxRate);

  const double next = u_ + rate * dt;
  if (next <= 0.0 || next >= 1.0) {
    u_ = clampUnit(next);
    speed_ = 0.0;
    rate_ = 0.0;
    return u_;
  }
  u_ = next;
  rate_ = rate;
  // Report the path speed actually realised, so the acceleration limit acts on it next tick.
  speed_ = rate * pathDerivative;
  return u_;
}

}  // namespace isc
