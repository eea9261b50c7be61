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
  bool wrapNearest(int joint, double reference, double& angle) const noexcept {
    // Inline: IK calls it for every joint of every candidate solution.
    constexpr double kTwoPi = 6.283185307179586476925;
    const double lo = lower[joint], hi = upper[joint];
    bool found = false;
    double best = angle;
    double bestDistance = 0.0;
    for (const double candidate : {angle, angle - kTwoPi, angle + kTwoPi}) {
      const double distance = candidate > reference ? candidate - reference : reference - candidate;
      const bool better = candidate >= lo && candidate <= hi && (!found || distance < bestDistance);
      best = better ? candidate : best;
      bestDistance = better ? distance : bestDistance;
      found = found || better;
    }
    if (found) angle = best;
    return found;
  }
  /// The same for all six joints at once, branch-free in simd::Double4 lanes (the IK's
  /// straight-line path runs it on every corrector sample). For angles within (-3pi, 3pi)
  /// and limits inside ±3pi (as ViperModel keeps them): then angle + 2pi k, k = -2..2, are
  /// all the candidates.
  bool wrapNearest(const JointVector& reference, JointVector& angle) const noexcept;
};

}  // namespace isc
