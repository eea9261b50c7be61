#pragma once
// Forward kinematics and the geometric Jacobian of the Viper model. All calls are
// allocation-free and noexcept: they run inside the 1 kHz loop.
#include <array>

#include "control/math/types.hpp"
#include "control/robot/viper_model.hpp"

namespace isc {

/// Base-to-frame transforms of one configuration: frame[i] = 0_T_(i+1) for the six
/// DH frames (i = 0..5) and frame[6] = 0_T_flange. The axis of joint k (1-based) is
/// the z axis of frame k-1 (frame 0 being the base).
struct LinkFrames {
  std::array<Pose, 7> frame{};

  const Pose& flange() const noexcept { return frame[6]; }
  /// Origin and z axis of the frame that carries joint k's axis (k = 0..5, 0-based).
  Vec3 jointOrigin(int k) const noexcept { return k == 0 ? Vec3::Zero() : Vec3(frame[k - 1].p); }
  Vec3 jointAxis(int k) const noexcept { return k == 0 ? Vec3::UnitZ() : Vec3(frame[k - 1].R.col(2)); }
};

/// sin and cos of the six DH angles θ_i = q_i + offset_i, what FK is made of. The closed-form
/// IK finds them algebraically on its way to q, so an FK right after an IK can take them
/// from there instead of evaluating them again.
/// No initialisers: the corrector declares one per sample, and zeroing it (a `rep stos`)
/// cost more than filling it.
struct JointTrig {
  std::array<double, 6> s;
  std::array<double, 6> c;
};

/// All six in one SIMD batch.
JointTrig jointTrig(const ViperModel& model, const JointVector& q) noexcept;

/// 0_T_flange (m).
Pose flangePose(const ViperModel& model, const JointVector& q) noexcept;

/// Every link frame and the flange.
void linkFrames(const ViperModel& model, const JointVector& q, LinkFrames& out) noexcept;
/// The same from the joints' sines and cosines (jointTrig, or an IK's).
void linkFrames(const ViperModel& model, const JointTrig& trig, LinkFrames& out) noexcept;

/// Geometric Jacobian of the flange in the base frame, rows (vx, vy, vz, wx, wy, wz):
/// the flange origin's linear velocity (m/s) and the angular velocity (rad/s) per joint rate.
Mat6 flangeJacobian(const ViperModel& model, const JointVector& q) noexcept;

/// The same Jacobian from frames already computed for q (no second FK).
Mat6 flangeJacobian(const LinkFrames& frames) noexcept;

/// Geometric Jacobian (linear rows only) of a point attached to link `link` (1..6,
/// frame `link`, or 7 for the flange), given in base coordinates (m): what moves the
/// closest points of collision geometry.
Eigen::Matrix<double, 3, 6> pointJacobian(const LinkFrames& frames, int link, const Vec3& point) noexcept;

}  // namespace isc
