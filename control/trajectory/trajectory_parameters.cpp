#include "control/trajectory/trajectory_parameters.hpp"

#include <cmath>

namespace isc {

std::array<double, kMaxControlPoints> TrajectoryParameters::linearGains(int controlPointCount) noexcept {
  std::array<double, kMaxControlPoints> k{};
  const int n = controlPointCount - 1;
  if (n <= 0) return k;
  for (int i = 0; i <= n && i < kMaxControlPoints; ++i) {
    k[static_cast<std::size_t>(i)] = static_cast<double>(i) / static_cast<double>(n);
  }
  return k;
}

ParameterList<TrajectoryParameters> TrajectoryParameters::parameters() {
  using P = TrajectoryParameters;
  static constexpr Parameter<P> kList[] = {
      {"control_points", &P::controlPointCount, "", Interval::closed(kMinControlPoints, kMaxControlPoints), 1.0,
       "n + 1, control points of γ and η"},
      {"approach_distance_m", &P::approachDistance, "m", Interval::closed(0.01, 2.0), 1.0,
       "r: the pre-grasp pose's distance from the object along the approach axis"},
      {"approach_axis", &P::approachAxis, "", Interval::closed(-1.0, 1.0), 1.0, "unit, object frame: z_G = −axis at the pre-grasp pose"},
      {"max_speed_m_s", &P::maxSpeed, "m/s", Interval::closed(1e-4, 1.0), 1.0, "v_max along the trajectory"},
      {"max_acceleration_m_s2", &P::maxAcceleration, "m/s²", Interval::closed(1e-4, 10.0), 1.0, "a_max of that speed"},
      {"max_angular_speed_rad_s", &P::maxAngularSpeed, "rad/s", Interval::closed(1e-4, 5.0), 1.0,
       "ω_max: the gripper's angular speed along the trajectory"},
      {"correction_hold_threshold_m_s", &P::correctionHoldThreshold, "m/s", Interval::closed(0.0, 1e9), 1.0,
       "motion along the trajectory is held while the correction is larger (1e9: never held)"},
  };
  return kList;
}

std::string TrajectoryParameters::validate() const {
  if (std::string why = checkRanges(*this, parameters()); !why.empty()) return why;
  if (std::abs(approachAxis.norm() - 1.0) > 1e-6) return "approach_axis: must be a unit vector";
  const auto n = static_cast<std::size_t>(controlPointCount - 1);
  if (operatorGains[0] != 0.0) return "operator_gains[0]: k_0 must be 0";
  if (operatorGains[n] != 1.0) return "operator_gains[" + std::to_string(n) + "]: k_n must be 1";
  for (std::size_t i = 1; i < n; ++i) {
    const double k = operatorGains[i];
    if (!std::isfinite(k) || k < 0.0 || k > 1.0) return "operator_gains[" + std::to_string(i) + "]: must be in [0, 1]";
  }
  return {};
}

}  // namespace isc
