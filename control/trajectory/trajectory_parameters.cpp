#include "control/trajectory/trajectory_parameters.hpp"

#include <cmath>

namespace isc {

namespace {

bool positiveFinite(double v) {
  return std::isfinite(v) && v > 0.0;
}

}  // namespace

std::array<double, kMaxControlPoints> TrajectoryParameters::linearGains(int controlPointCount) noexcept {
  std::array<double, kMaxControlPoints> k{};
  const int n = controlPointCount - 1;
  if (n <= 0) return k;
  for (int i = 0; i <= n && i < kMaxControlPoints; ++i) {
    k[static_cast<std::size_t>(i)] = static_cast<double>(i) / static_cast<double>(n);
  }
  return k;
}

std::string TrajectoryParameters::validate() const {
  if (controlPointCount < kMinControlPoints || controlPointCount > kMaxControlPoints) {
    return "trajectory.controlPointCount must be in [" + std::to_string(kMinControlPoints) + ", " +
           std::to_string(kMaxControlPoints) + "], got " + std::to_string(controlPointCount);
  }
  const auto n = static_cast<std::size_t>(controlPointCount - 1);
  if (operatorGains[0] != 0.0) return "trajectory.operatorGains[0] (k_0) must be 0";
  if (operatorGains[n] != 1.0) return "trajectory.operatorGains[n] (k_n) must be 1";
  for (std::size_t i = 1; i < n; ++i) {
    const double k = operatorGains[i];
    if (!std::isfinite(k) || k < 0.0 || k > 1.0) {
      return "trajectory.operatorGains[" + std::to_string(i) + "] must be in [0, 1]";
    }
  }
  if (!positiveFinite(approachDistance)) return "trajectory.approachDistance (m) must be finite and > 0";
  if (!approachAxis.allFinite() || std::abs(approachAxis.norm() - 1.0) > 1e-6) {
    return "trajectory.approachAxis must be a unit vector";
  }
  if (!positiveFinite(maxSpeed)) return "trajectory.maxSpeed (m/s) must be finite and > 0";
  if (!positiveFinite(maxAcceleration)) return "trajectory.maxAcceleration (m/s^2) must be finite and > 0";
  if (!positiveFinite(maxAngularSpeed)) return "trajectory.maxAngularSpeed (rad/s) must be finite and > 0";
  if (!std::isfinite(correctionHoldThreshold) || correctionHoldThreshold < 0.0) {
    return "trajectory.correctionHoldThreshold must be finite and >= 0";
  }
  return {};
}

}  // namespace isc
