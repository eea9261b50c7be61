#pragma once
// Image-based visual servo of the camera arm (Sect. III-E): keeps the object and the
// gripper centred and spread in the image. Camera twist from the damped pseudo-inverse
// of the task Jacobian A = L · J_cam (features w.r.t. camera-arm joint rates), a
// feed-forward term for the gripper's known motion, and in the task's null space a minimum
// view depth and joint-limit avoidance; the result is rate- and range-limited joint targets.
//
// The three features leave three of the camera's six degrees of freedom free; one of them
// trades the camera's distance against the obliquity of its view of the pair (at a given
// spread, the more obliquely the pair is seen, the nearer the camera must stand to one of
// them). Left free, where the camera ends up depends on the path: at the end of experiment
// 1 it stood 0.18 m from the gripper and 0.30 m from the object, where the gripper's tags
// (which reach 0.1 m from its origin) run out of the image (docs/vision.md, "In the closed
// loop"). A point nearer than `min_view_depth_m` makes the camera back away from it in the
// features' null space (turning the pair's view square on, the spread kept), with what is
// left of the joint-rate budget, so the features' task is never slowed by it.
//
// The joint target is integrated from the previous *command*, not from the measured
// joints: the drives track a position target with a lag (first order, ~20 ms), so
// q + qdot·dt is only qdot·dt ahead of where the arm already is and the arm would move at
// dt/τ of the commanded rate (5 % at 1 kHz against 20 ms). Integrating the command makes
// the target run at qdot and the drive follow it a lag behind (docs/simulation.md).
#include <cstdint>

#include "control/camera/image_features.hpp"
#include "control/math/types.hpp"
#include "control/parameters/parameter.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "control/robot/viper_model.hpp"

namespace isc {

struct CameraServoParameters {
  Pose flangeToCamera;              ///< eMc: camera frame in the camera arm's flange frame
  double gain = 1.0;                ///< lambda (1/s): feature error decay rate
  double spread = 0.4;              ///< desired image distance of object and gripper (normalised units)
  double damping = 0.05;            ///< mu of the damped pseudo-inverse (rad/s scale)
  double maxJointSpeed = 0.5;       ///< rad/s, every joint
  double jointLimitGain = 1.0;      ///< 1/s: pull away from the soft limits, in the null space
  double jointLimitBand = 0.3;      ///< rad: the pull acts within this band of a soft limit
  double minDepth = 0.05;           ///< m: a point closer than this (or behind) is not servoed on
  double minViewDepth = 0.3;        ///< m: the camera backs away from a nearer point, in the null space (0: off)

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<CameraServoParameters> parameters();
  /// Empty when valid, else "<key>: why".
  std::string validate() const;
};

enum class CameraServoStatus : std::uint8_t {
  kServoing = 0,
  kFeaturesInvalid,  ///< a point behind the camera or both points coincide: hold
};

struct CameraServoOutput {
  JointVector qdot = JointVector::Zero();     ///< rad/s, rate-limited
  JointVector qTarget = JointVector::Zero();  ///< rad: qCommand + qdot dt, inside the soft limits
  Vec3 error = Vec3::Zero();                  ///< s - s*
  CameraServoStatus status = CameraServoStatus::kFeaturesInvalid;
};

/// One servo step.
/// - q: measured camera arm joints (rad), where the camera is (its Jacobian); cameraArm:
///   its model; the camera arm's frames are its own base frame.
/// - qCommand: the joint target sent last tick (rad), which the next one continues from
///   (the caller holds it, and sets it to the measured joints at start-up and whenever the
///   drives are (re-)enabled, so that the target never jumps). Held when there is nothing
///   to servo on.
/// - objectInCamera, gripperInCamera: the two points (m) in the camera frame (from vision).
/// - gripperVelocityInCamera: the gripper origin's known velocity (m/s) in the camera
///   frame, from the gripper arm's commanded motion (feed-forward); zero if unknown.
CameraServoOutput cameraServoStep(const ViperModel& cameraArm, const CameraServoParameters& params,
                                  const JointVector& q, const JointVector& qCommand, const Vec3& objectInCamera,
                                  const Vec3& gripperInCamera, const Vec3& gripperVelocityInCamera,
                                  double dt) noexcept;

/// Geometric Jacobian of the camera frame in the camera frame: [v; w] of the camera
/// (m/s, rad/s) per joint rate.
Mat6 cameraJacobian(const LinkFrames& frames, const Pose& flangeToCamera) noexcept;

}  // namespace isc
