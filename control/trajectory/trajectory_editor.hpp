#pragma once
// Trajectory updates (Fig. 3): merges the operator's reshaping (eq. 6) and the autonomous
// correction into the control points, eq. (3)-(5), once per tick.
#include <array>

#include "control/math/types.hpp"
#include "control/trajectory/motion_directions.hpp"
#include "control/trajectory/trajectory.hpp"
#include "control/trajectory/trajectory_parameters.hpp"

namespace isc {

/// (ẋ_i, ω_i) for every control point i = 0..n (object frame, m/s and rad/s); entries past n
/// are ignored.
using ControlPointTwists = std::array<ControlPointTwist, kMaxControlPoints>;

enum class EditStatus {
  kApplied,         ///< control points j+1..n moved
  kNothingToEdit,   ///< u_now is in the last span: every control point acts on the current pose
  kNonFiniteInput,  ///< λ, a correction or dt was not finite: nothing changed
  kInvalidStep,     ///< dt <= 0: nothing changed
};

class TrajectoryEditor {
 public:
  /// Keeps K_H (params.operatorGains, params.controlPointCount); params must be valid.
  explicit TrajectoryEditor(const TrajectoryParameters& params) noexcept
      : gains_(params.operatorGains), count_(params.controlPointCount) {}

  /// One tick of eq. (3)-(5) for the control points i > j, j = span(u_now): those do not act on
  /// γ(u_now), η(u_now), so the gripper never jumps; 0..j stay frozen.
  ///   x_i ← x_i + (ẋ_H,i + ẋ_A,i) dt
  ///   p_i ← exp(ω_H,i dt) · exp(ω_A,i dt) · p_i
  /// with ẋ_H,i, ω_H,i = k_H,i Q_i(x_i) λ (eq. 6) and world (object-frame) angular velocities;
  /// exp is the full-angle exp of so3.hpp, i.e. the paper's exp(½ ∫ω dt) of eq. (5). p_i is
  /// renormalised and kept in p_{i-1}'s hemisphere. λ dimensionless, dt (s).
  EditStatus apply(Trajectory& trajectory, double uNow, const Vec3& lambda, const ControlPointTwists& autonomous,
                   double dt) const noexcept;

 private:
  std::array<double, kMaxControlPoints> gains_;
  int count_;
};

}  // namespace isc
