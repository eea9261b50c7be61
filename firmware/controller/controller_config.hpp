#pragma once
// Everything the control step needs, built once at start-up from the system config.
#include <optional>

#include "control/camera/camera_servo.hpp"
#include "control/corrector/corrector.hpp"
#include "control/corrector/force_cue.hpp"
#include "control/costs/cost_sum.hpp"
#include "control/haptics/master_coupling.hpp"
#include "control/haptics/pspm_modulator.hpp"
#include "control/parameters/parameter.hpp"
#include "control/robot/viper_model.hpp"
#include "control/trajectory/trajectory_parameters.hpp"

namespace isc {

/// Joint-space limits of the gripper arm's command (what the drives may be asked to do).
struct CommandLimits {
  JointVector maxVelocity = JointVector::Constant(0.5);       ///< rad/s
  JointVector maxAcceleration = JointVector::Constant(2.0);   ///< rad/s²
};

/// How the object pose in the gripper arm's base frame is estimated from vision.
struct EstimatorParameters {
  double timeConstant = 0.5;  ///< s: first-order filter on bT_o (vision noise must not shake the target)
  double maxJump = 0.05;      ///< m: a new estimate farther than this from the filtered one is rejected
  /// Frames averaged before the first estimate is trusted and the trajectory planned from it:
  /// one frame's noise would otherwise stay in the plan, and the arm move as the filter
  /// forgets it.
  int settleFrames = 10;

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<EstimatorParameters> parameters();
};

struct ControllerConfig {
  double period = 0.001;  ///< s, the tick
  std::optional<ViperModel> gripperArm;
  std::optional<ViperModel> cameraArm;
  Pose cameraArmBase;  ///< camera arm base in the gripper arm's base frame
  TrajectoryParameters trajectory;
  CorrectorParameters corrector;  ///< includes flangeToGripper
  CostParameters costs;
  CollisionScene scene;
  ForceCueParameters cue;
  MasterCouplingParameters master;
  PspmParameters pspm;
  /// [haptics] coupling: true ("device"), the device end renders the coupling spring and
  /// PSPM on its own samples from the set-point ψ the firmware sends (passive whatever the
  /// link's delay, docs/haptics.md); false ("firmware"), the firmware computes τ and the
  /// device applies it as received (passive only for a short round trip).
  bool couplingAtDevice = false;
  CameraServoParameters cameraServo;  ///< includes flangeToCamera
  CommandLimits gripperCommand;
  EstimatorParameters estimator;
};

}  // namespace isc
