#pragma once
// The control law of one tick as a pure step on plain values (libfranka's read → step →
// write, with the step here): the firmware reads every HAL input into ControllerInputs,
// calls step(), and writes ControllerOutputs. Everything here is allocated at
// construction; step() is noexcept, allocation-free and bounded.
//
// Per tick, in order (docs/architecture.md):
//   estimate  bT_o from vision and the gripper arm's FK (filtered; plans γ0, η0 once);
//   operator  λ = K_λ y_M, λ_u (eq. 14);
//   edit      control points += operator and corrector velocities (eq. 3–6);
//   along     u moved by λ_u when the correction has settled;
//   corrector one share of the pass over [u, 1] (eq. 8–12);
//   cues      f = K_τ Q† Π (eq. 16), ψ = K_M⁻¹ f, PSPM → ψ̄, τ (eq. 17);
//   camera    IBVS step of the camera arm;
//   gripper   IK at u, rate- and acceleration-limited joint command.
#include <cstdint>
#include <limits>
#include <memory>

#include "control/camera/camera_servo.hpp"
#include "control/corrector/corrector.hpp"
#include "control/corrector/force_cue.hpp"
#include "control/haptics/master_coupling.hpp"
#include "control/haptics/pspm_modulator.hpp"
#include "control/trajectory/along_trajectory_motion.hpp"
#include "control/trajectory/trajectory.hpp"
#include "control/trajectory/trajectory_editor.hpp"
#include "firmware/controller/controller_config.hpp"
#include "firmware/controller/joint_command.hpp"
#include "firmware/controller/joint_history.hpp"
#include "firmware/loop/phase_timer.hpp"

namespace isc {

/// What the safety layer allows this tick.
struct ControllerPermissions {
  bool edit = true;      ///< trajectory edits and motion along it (false: vision stale)
  bool force = true;     ///< haptic force (false: link lost, deadman released)
  bool moveArms = true;  ///< new arm targets (false: hold the last command / stopping)
};

struct ControllerInputs {
  double t = 0.0;                                   ///< s
  MasterVector y = MasterVector::Zero();            ///< device positions (m, m, m, rad)
  JointVector qGripper = JointVector::Zero();       ///< measured (rad)
  JointVector qCamera = JointVector::Zero();        ///< measured (rad)
  bool visionNew = false;                           ///< a new, valid sample this tick
  Pose cTo, cTg;                                    ///< latest valid vision poses (camera frame)
  double visionCaptureT = 0.0;                      ///< s, on t's time base: when cTo, cTg were captured
  bool visionUsable = false;                        ///< cTo, cTg hold a valid (possibly old) sample
  ControllerPermissions allow;
};

enum class ControllerPhase : std::uint8_t {
  kWaitingForVision = 0,  ///< no object estimate yet: arms held, no force
  kRunning = 1,
};

struct ControllerOutputs {
  MasterVector tau = MasterVector::Zero();          ///< N, N, N, Nm
  /// ψ = K_M⁻¹ f, the coupling's set-point (m, m, m, rad), for a device that renders the coupling.
  MasterVector psi = MasterVector::Zero();
  JointVector qGripperCommand = JointVector::Zero();
  JointVector qCameraCommand = JointVector::Zero();
  bool gripperIkFailed = false;                     ///< the pose at u had no IK solution: command held
  ControllerPhase phase = ControllerPhase::kWaitingForVision;
};

/// The quantities telemetry and the summary report, updated by every step().
struct ControllerTelemetry {
  double u = 0.0;
  Vec3 lambda = Vec3::Zero();
  double lambda_u = 0.0;
  Vec3 f = Vec3::Zero();
  Vec3 lambdaA = Vec3::Zero();         ///< Q†_W Π (eq. 16 before K_τ), unclamped
  Vec3 lambdaAAngular = Vec3::Zero();  ///< the part of lambdaA from Π's rotations (ForceCue)
  CostBreakdown cost;             ///< H and its terms at the current pose
  double H_traj = 0.0;            ///< ∫_{u}^1 H du of the last complete corrector pass
  MasterVector psi = MasterVector::Zero();
  MasterVector psiBar = MasterVector::Zero();
  double tank = 0.0;              ///< PSPM reservoir (J)
  Pose gripInObject;              ///< commanded gripper pose oT_g(u)
  Pose baseToObject;              ///< filtered bT_o
  std::uint64_t correctorPasses = 0;
  double correctionMagnitude = 0.0;
  bool correctionActive = false;
  int rejectedVisionJumps = 0;
  /// The camera arm's view (Sect. III-E) in the latest usable vision sample, normalised
  /// image coordinates (X/Z, Y/Z); NaN when there is none (before the first sample, vision
  /// stale) or a point is not in front of the camera.
  Eigen::Vector2d imageGripper = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector2d imageObject = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// The servo's features s = (x_mid, y_mid, spread); NaN as above or when the points coincide.
  Vec3 imageFeatures = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
};

class SharedController {
 public:
  /// Builds every part from config (throws std::invalid_argument naming the part).
  explicit SharedController(const ControllerConfig& config);

  /// Sets the held commands to the measured configurations (start-up, recovery).
  void reset(const JointVector& qGripper, const JointVector& qCamera, const MasterVector& y) noexcept;

  /// One tick. timer (optional) gets a mark at the end of each of the step's phases.
  void step(const ControllerInputs& in, ControllerOutputs& out, PhaseTimer* timer = nullptr) noexcept;

  const ControllerTelemetry& telemetry() const noexcept { return telemetry_; }
  const Trajectory& trajectory() const noexcept { return trajectory_; }
  ControllerPhase phase() const noexcept { return phase_; }
  const ControllerConfig& config() const noexcept { return config_; }
  /// The passivity layer: K_M, B_M the coupling's ([haptics]), T the tick (period_s).
  const PspmModulator& pspm() const noexcept { return pspm_; }
  /// The gripper pose (base frame) the kinematics give for q.
  Pose gripperPose(const JointVector& q) const noexcept;

 private:
  void estimate(const ControllerInputs& in) noexcept;
  void settle(const Pose& measured) noexcept;
  void planInitialTrajectory(const JointVector& q) noexcept;
  void commandGripper(const ControllerInputs& in, ControllerOutputs& out) noexcept;
  void commandCamera(const ControllerInputs& in, ControllerOutputs& out) noexcept;
  void observeImage(const ControllerInputs& in) noexcept;
  void haptics(const ControllerInputs& in, ControllerOutputs& out) noexcept;

  ControllerConfig config_;
  /// Each of the object estimate's two filter stages' step per tick (time_constant_s / 2 each).
  double estimateAlpha_;
  const ViperModel& gripperArm_;
  const ViperModel& cameraArm_;
  std::unique_ptr<Corrector> corrector_;  ///< its workspace holds ~20 KiB of placed obstacles: on the heap, once
  MasterCoupling coupling_;
  PspmModulator pspm_;
  TrajectoryEditor editor_;
  AlongTrajectoryMotion along_;
  Trajectory trajectory_;

  ControllerPhase phase_ = ControllerPhase::kWaitingForVision;
  bool haveEstimate_ = false;
  int settledFrames_ = 0;  ///< frames averaged into the first estimate so far
  JointHistory gripperHistory_;  ///< q of the last ticks: vision meets the arm of its capture time
  Pose baseToObject_;
  Pose target_;  ///< latest accepted vision measurement of bT_o
  Pose smoothed_;  ///< the estimate's first filter stage (baseToObject_ is the second)
  Pose gripTarget_;  ///< the commanded gripper pose in the object frame, oT_g(u): what the arm is driven to
  /// Vision samples in a row that jumped beyond maxJump; after kResyncAfter the estimate follows.
  int consecutiveJumps_ = 0;
  static constexpr int kResyncAfter = 10;
  MasterVector yPrev_ = MasterVector::Zero();
  JointCommandState command_;  ///< the gripper arm's joint command
  JointVector qCameraCommand_ = JointVector::Zero();
  Vec3 lastGripperPosition_ = Vec3::Zero();  ///< base frame, for the camera's feed-forward
  Vec3 gripperVelocity_ = Vec3::Zero();
  ControllerTelemetry telemetry_;
};

}  // namespace isc
