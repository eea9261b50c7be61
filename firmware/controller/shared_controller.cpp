#include "firmware/controller/shared_controller.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "control/robot/viper_ik.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "control/trajectory/initial_trajectory.hpp"

namespace isc {
namespace {

const ControllerConfig& checked(const ControllerConfig& c) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!c.gripperArm || !c.cameraArm) fail("controller: both arm models are required");
  if (!(c.period > 0.0 && c.period <= 0.01)) fail("period_s: must be in (0, 0.01]");
  if (const std::string why = c.trajectory.validate(); !why.empty()) fail("trajectory." + why);
  if (const std::string why = c.corrector.validate(); !why.empty()) fail("corrector." + why);
  if (const std::string why = c.cue.validate(); !why.empty()) fail("cue." + why);
  if (const std::string why = c.cameraServo.validate(); !why.empty()) fail("camera_servo." + why);
  if ((c.gripperCommand.maxVelocity.array() <= 0.0).any() || (c.gripperCommand.maxAcceleration.array() <= 0.0).any()) {
    fail("gripper_arm.command: velocity and acceleration limits must be > 0");
  }
  if (!(c.estimator.timeConstant > 0.0) || !(c.estimator.maxJump > 0.0)) {
    fail("estimator: time_constant_s and max_jump_m must be > 0");
  }
  return c;
}

}  // namespace

SharedController::SharedController(const ControllerConfig& config)
    : config_(checked(config)),
      estimateAlpha_(1.0 - std::exp(-2.0 * config_.period / config_.estimator.timeConstant)),
      gripperArm_(*config_.gripperArm),
      cameraArm_(*config_.cameraArm),
      corrector_(std::make_unique<Corrector>(gripperArm_, ConstraintCost(gripperArm_.limits(), config_.scene, config_.costs),
                                             config_.corrector)),
      coupling_(config_.master),
      pspm_(config_.master, config_.period, config_.pspm),
      editor_(config_.trajectory),
      along_(config_.trajectory),
      trajectory_(config_.trajectory.controlPointCount) {
  // The reservoir holds E(0) from the start: until the first valid measurement resets the
  // controller (on the bench the CAN drives report a few ticks late, and step() does no haptics
  // while it waits for vision) the telemetry's `tank` must say so, not its default 0.
  telemetry_.tank = pspm_.reservoir();
}

Pose SharedController::gripperPose(const JointVector& q) const noexcept {
  return flangePose(gripperArm_, q) * config_.corrector.flangeToGripper;
}

void SharedController::reset(const JointVector& qGripper, const JointVector& qCamera, const MasterVector& y) noexcept {
  command_ = JointCommandState{qGripper, JointVector::Zero(), qGripper, false};
  // Only joints measured from here on are real (before the first reset they may be a
  // driver's placeholders): a capture older than them meets the oldest.
  gripperHistory_.clear();
  qCameraCommand_ = qCamera;
  lastGripperPosition_ = gripperPose(qGripper).p;
  gripperVelocity_.setZero();
  pspm_.reset(y, MasterVector::Zero(), config_.pspm.E_0);
  yPrev_ = y;
  telemetry_.tank = pspm_.reservoir();
}

void SharedController::estimate(const ControllerInputs& in) noexcept {
  if (in.visionNew) {
    // bT_o = bT_g(FK(q)) · (cT_g)⁻¹ · cT_o with q of the capture's instant: the camera
    // arm's calibration cancels out, and so does the gripper's motion since the capture.
    const Pose measured = gripperPose(gripperHistory_.at(in.visionCaptureT)) * in.cTg.inverse() * in.cTo;
    if (!measured.R.allFinite() || !measured.p.allFinite()) {
      ++telemetry_.rejectedVisionJumps;
    } else if (!haveEstimate_) {
      settle(measured);
      return;
    } else if ((measured.p - target_.p).norm() > config_.estimator.maxJump && ++consecutiveJumps_ < kResyncAfter) {
      ++telemetry_.rejectedVisionJumps;  // an outlier: not followed blindly
    } else {
      // Consistent with the estimate, or consistently elsewhere (the object did move):
      // follow, through the filter.
      target_ = measured;
      consecutiveJumps_ = 0;
    }
  }
  if (!haveEstimate_) return;
  // Two first-order stages of time_constant_s / 2 every tick towards the latest accepted
  // measurement (the noise bandwidth of one stage of time_constant_s). One stage would move
  // smoothly but change its velocity at every frame by the frame's step / τ, and the joint
  // command, which rides the target's velocity under an acceleration limit, would overshoot
  // each change (±9 mrad on q3 at idle with the default noise); after two stages only the
  // acceleration steps.
  const double alpha = estimateAlpha_;
  auto follow = [alpha](Pose& pose, const Pose& towards) {
    pose.p += alpha * (towards.p - pose.p);
    pose.R = Quat(pose.R).slerp(alpha, Quat(towards.R)).normalized().toRotationMatrix();
  };
  follow(smoothed_, target_);
  follow(baseToObject_, smoothed_);
}

void SharedController::settle(const Pose& measured) noexcept {
  // The first estimate is the mean of settle_frames frames (the object stands still while
  // the controller waits): the running mean, a slerp by 1/n for the orientation. A frame
  // farther than max_jump from the mean starts it again from that frame.
  if (settledFrames_ > 0 && (measured.p - target_.p).norm() > config_.estimator.maxJump) {
    ++telemetry_.rejectedVisionJumps;
    settledFrames_ = 0;
  }
  ++settledFrames_;
  if (settledFrames_ == 1) {
    target_ = measured;
  } else {
    const double w = 1.0 / settledFrames_;
    target_.p += w * (measured.p - target_.p);
    target_.R = Quat(target_.R).slerp(w, Quat(measured.R)).normalized().toRotationMatrix();
  }
  if (settledFrames_ >= config_.estimator.settleFrames) {
    smoothed_ = baseToObject_ = target_;
    haveEstimate_ = true;
  }
}

void SharedController::planInitialTrajectory(const JointVector& q) noexcept {
  const Pose start = baseToObject_.inverse() * gripperPose(q);
  trajectory_ = initialTrajectory(start, config_.trajectory);
  along_.reset(0.0);
}

void SharedController::haptics(const ControllerInputs& in, ControllerOutputs& out) noexcept {
  const CorrectionResult& r = corrector_->result();
  const ForceCue cue = forceCue(trajectory_, config_.trajectory.operatorGains, r.twist, r.firstMovable, config_.cue);
  const MasterVector psi = coupling_.setPosition(cue.f);
  const MasterVector yPrev = yPrev_;
  const MasterVector& psiBar = pspm_.update(in.y, psi);
  // The backward difference PSPM's harvested dissipation assumes (no filtered velocity).
  const MasterVector yDot = (in.y - yPrev) / config_.period;
  yPrev_ = in.y;
  out.tau = in.allow.force ? coupling_.force(in.y, yDot, psiBar) : MasterVector::Zero();
  out.psi = psi;
  telemetry_.f = cue.f;
  telemetry_.lambdaA = cue.lambdaA;
  telemetry_.lambdaAAngular = cue.lambdaAngular;
  telemetry_.psi = psi;
  telemetry_.psiBar = psiBar;
  telemetry_.tank = pspm_.reservoir();
}

void SharedController::commandCamera(const ControllerInputs& in, ControllerOutputs& out) noexcept {
  if (in.allow.moveArms && in.visionUsable) {
    const Pose baseToCamera = config_.cameraArmBase * flangePose(cameraArm_, in.qCamera) * config_.cameraServo.flangeToCamera;
    const Vec3 velocityInCamera = baseToCamera.R.transpose() * gripperVelocity_;
    // From the held command (as the gripper's): reset() sets it to the measured joints at
    // start-up and on every resume, and it is held while the arms may not move, so the
    // target runs at the servo's rate and never jumps.
    const CameraServoOutput servo = cameraServoStep(cameraArm_, config_.cameraServo, in.qCamera, qCameraCommand_,
                                                    in.cTo.p, in.cTg.p, velocityInCamera, config_.period);
    if (servo.status == CameraServoStatus::kServoing) qCameraCommand_ = servo.qTarget;
  }
  out.qCameraCommand = qCameraCommand_;
  observeImage(in);
}

void SharedController::observeImage(const ControllerInputs& in) noexcept {
  // What the servo sees, also while it may not move (telemetry's img_* columns). NaN says
  // "no view": no usable sample, a point not in front of the camera, or coincident points.
  constexpr double kNoView = std::numeric_limits<double>::quiet_NaN();
  telemetry_.imageObject.setConstant(kNoView);
  telemetry_.imageGripper.setConstant(kNoView);
  telemetry_.imageFeatures.setConstant(kNoView);
  ImagePoint object, gripper;
  FeatureSet features;
  const double minDepth = config_.cameraServo.minDepth;
  if (!in.visionUsable || !projectPoint(in.cTo.p, minDepth, object) || !projectPoint(in.cTg.p, minDepth, gripper)) {
    return;
  }
  telemetry_.imageObject = Eigen::Vector2d(object.x, object.y);
  telemetry_.imageGripper = Eigen::Vector2d(gripper.x, gripper.y);
  if (computeFeatures(object, gripper, features)) telemetry_.imageFeatures = features.s;
}

void SharedController::commandGripper(const ControllerInputs& in, ControllerOutputs& out) noexcept {
  const double dt = config_.period;
  out.gripperIkFailed = false;
  if (in.allow.moveArms) {
    const Pose target = baseToObject_ * gripTarget_ * config_.corrector.flangeToGripper.inverse();
    JointVector qDesired;
    if (solveIkNearest(gripperArm_, target, command_.q, qDesired) == IkStatus::kOk) {
      stepJointCommand(command_, qDesired, config_.gripperCommand, gripperArm_.limits(), dt);
    } else {
      out.gripperIkFailed = true;  // never chase a pose the arm cannot take: brake and hold
      brakeJointCommand(command_, config_.gripperCommand, gripperArm_.limits(), dt);
    }
  } else {
    command_.qdot.setZero();  // held where it is (the drives stop by themselves)
    command_.haveTarget = false;
  }
  out.qGripperCommand = command_.q;
  const Vec3 p = gripperPose(command_.q).p;
  gripperVelocity_ = (p - lastGripperPosition_) / dt;
  lastGripperPosition_ = p;
}

void SharedController::step(const ControllerInputs& in, ControllerOutputs& out, PhaseTimer* timer) noexcept {
  const double dt = config_.period;
  auto mark = [timer](TickPhase p) {
    if (timer) timer->mark(p);
  };
  gripperHistory_.push(in.t, in.qGripper);
  estimate(in);
  mark(TickPhase::kEstimation);
  if (phase_ == ControllerPhase::kWaitingForVision) {
    if (haveEstimate_) {
      planInitialTrajectory(in.qGripper);
      phase_ = ControllerPhase::kRunning;
    } else {
      yPrev_ = in.y;
      out.tau.setZero();
      out.qGripperCommand = command_.q;
      out.qCameraCommand = qCameraCommand_;
      out.phase = phase_;
      return;
    }
  }
  out.phase = phase_;

  const MasterCommand command = coupling_.command(in.y);
  telemetry_.lambda = command.lambda;
  telemetry_.lambda_u = command.lambda_u;
  mark(TickPhase::kOperatorCommand);

  const CorrectionResult& result = corrector_->result();
  if (in.allow.edit) {
    editor_.apply(trajectory_, along_.u(), command.lambda, result.twist, dt);
  }
  // Hysteresis: hold above the threshold, release below half of it, so a correction
  // hovering at the threshold does not toggle the motion every pass.
  const double threshold = config_.trajectory.correctionHoldThreshold;
  telemetry_.correctionActive = telemetry_.correctionActive ? result.magnitude > 0.5 * threshold
                                                            : result.magnitude > threshold;
  const double u = along_.step(trajectory_, command.lambda_u, telemetry_.correctionActive || !in.allow.edit, dt);
  mark(TickPhase::kTrajectoryEdit);

  LinkFrames cameraFrames;
  linkFrames(cameraArm_, in.qCamera, cameraFrames);
  corrector_->step(trajectory_, u, baseToObject_, in.qGripper, cameraFrames);
  mark(TickPhase::kCorrector);

  haptics(in, out);
  mark(TickPhase::kCuesPspm);
  telemetry_.u = u;
  gripTarget_ = trajectory_.pose(u);
  telemetry_.gripInObject = gripTarget_;
  telemetry_.baseToObject = baseToObject_;
  commandCamera(in, out);
  mark(TickPhase::kCameraArm);
  commandGripper(in, out);
  mark(TickPhase::kGripperArm);

  const CorrectionResult& latest = corrector_->result();
  telemetry_.cost = latest.atStart;
  telemetry_.H_traj = latest.integratedCost;
  telemetry_.correctorPasses = latest.pass;
  telemetry_.correctionMagnitude = latest.magnitude;
}

}  // namespace isc
