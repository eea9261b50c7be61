#pragma once
// Parameters of the trajectory layer, declared once with unit, range and default (STYLE.md, 10).
// Loaded from the configuration and checked by validate() before the loop starts.
#include <array>
#include <string>

#include "control/math/types.hpp"
#include "control/parameters/parameter.hpp"
#include "control/trajectory/trajectory_capacities.hpp"

namespace isc {

struct TrajectoryParameters {
  /// n + 1, control points of γ and η, in [kMinControlPoints, kMaxControlPoints].
  int controlPointCount = 10;
  /// K_H = [0, k_1, …, k_{n-1}, 1] of eq. (6), dimensionless; k_0 = 0 (x_0, p_0 never move),
  /// k_n = 1 (the last point moves fully), others in [0, 1]; entries past n are ignored.
  std::array<double, kMaxControlPoints> operatorGains = linearGains(10);
  /// r (m): distance of the pre-grasp pose from the object origin along the approach axis.
  double approachDistance = 0.15;
  /// Approach axis, unit, object frame: the pre-grasp position is r · axis and z_G = -axis.
  Vec3 approachAxis = Vec3::UnitZ();
  /// v_max (m/s): largest Cartesian gripper speed commanded along the trajectory by λ_u.
  double maxSpeed = 0.05;
  /// a_max (m/s²): largest change rate of that speed.
  double maxAcceleration = 0.2;
  /// ω_max (rad/s): largest gripper angular speed along the trajectory (a path that turns on
  /// the spot has dγ/du ≈ 0, where v_max alone would not bound du/dt).
  double maxAngularSpeed = 0.5;
  /// Size of the autonomous correction above which motion along the trajectory is held
  /// (paper, III-B: only "when all the autonomous corrections are completed"). The caller
  /// compares its correction measure (m/s) with it and sets correctionActive.
  double correctionHoldThreshold = 1e-3;

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<TrajectoryParameters> parameters();
  /// Empty when valid, otherwise the first problem found, naming the parameter.
  std::string validate() const;

  /// k_i = i / n for the given n + 1: the edit fades in along the trajectory.
  static std::array<double, kMaxControlPoints> linearGains(int controlPointCount) noexcept;
};

}  // namespace isc
