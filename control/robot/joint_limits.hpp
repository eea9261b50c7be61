#pragma once
#include "control/math/types.hpp"

namespace isc {

/// Mechanical joint range of a 6-axis arm (rad) and a safety margin (rad) inside it.
/// The hard range [lower, upper] is what the mechanics allow; the soft range
/// [lower + margin, upper - margin] is what the firmware ever commands.
struct JointLimits {
  JointVector lower = JointVector::Constant(-1.0);
  JointVector upper = JointVector::Constant(1.0);
  JointVector margin = JointVector::Zero();

  bool contains(const JointVector& q) const noexcept;
  bool containsSoft(const JointVector& q) const noexcept;
  /// Smallest distance of any joint to its hard limit (rad); negative when outside.
  double minMargin(const JointVector& q) const noexcept;
  /// q clamped into the soft range.
  JointVector clampSoft(const JointVector& q) const noexcept;
  /// Of angle, angle - 2pi and angle + 2pi, the one within [lower_i, upper_i] nearest
  /// to reference; false (and angle untouched) when none is within.
  bool wrapNearest(int joint, double reference, double& angle) const noexcept;
};

}  // namespace isc
