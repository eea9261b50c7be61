#include "firmware/loop/firmware_loop.hpp"

#include <algorithm>
#include <cmath>

namespace isc {
namespace {

std::array<double, 6> toArray(const JointVector& q) noexcept {
  return {q[0], q[1], q[2], q[3], q[4], q[5]};
}

bool poseUsable(const hal::VisionSample& s) noexcept {
  return s.cToQuality != hal::PoseQuality::kLost && s.cTgQuality != hal::PoseQuality::kLost;
}

}  // namespace

FirmwareLoop::FirmwareLoop(const SystemConfig& config, Devices devices, TelemetryWriter* telemetry,
                           PhaseTimer::Clock phaseClock)
    : config_(config),
      dev_(devices),
      telemetry_(telemetry),
      controller_(config_.controller),
      safety_(config_.safety, config_.controller.gripperArm->limits(), config_.controller.cameraArm->limits()),
      timer_(phaseClock) {
  if (const std::string why = config_.safety.validate(); !why.empty()) throw std::invalid_argument("safety." + why);
  const double dt = config_.controller.period;
  // A command may move each joint by at most its velocity limit per tick (plus rounding).
  maxStep_ = config_.controller.gripperCommand.maxVelocity.cwiseMax(
                 JointVector::Constant(config_.controller.cameraServo.maxJointSpeed)) * dt * (1.0 + 1e-9);
}

void FirmwareLoop::start() noexcept {
  startTime_ = dev_.clock.now();
  previousNow_ = startTime_;
  started_ = true;
}

void FirmwareLoop::requestShutdown() noexcept { safety_.requestShutdown(dev_.clock.now() - startTime_); }

void FirmwareLoop::finish() noexcept {
  hal::HapticCommand off;
  off.forcesEnabled = false;
  checked(dev_.haptic.write(off));
  if (telemetry_) telemetry_->markStopped();
}

bool FirmwareLoop::checked(hal::DriveResult r) noexcept {
  if (r == hal::DriveResult::kOk) return true;
  writeFailedThisTick_ = true;
  ++writeFailures_;
  return false;
}

bool FirmwareLoop::checked(hal::HapticWriteResult r) noexcept {
  if (r == hal::HapticWriteResult::kOk) return true;
  writeFailedThisTick_ = true;
  ++writeFailures_;
  return false;
}

void FirmwareLoop::readInputs(Readings& in) noexcept {
  in.now = dev_.clock.now();
  in.haptic = dev_.haptic.read();
  in.gripper = dev_.gripperArm.read();
  in.camera = dev_.cameraArm.read();
  const hal::VisionReading vision = dev_.vision.latest();
  in.visionUntrusted = vision.status == hal::VisionReadStatus::kUntrusted;
  if (vision.status == hal::VisionReadStatus::kNewSample && poseUsable(vision.sample)) {
    // The tracker stamps its image on this host's CLOCK_MONOTONIC: a capture time ahead of
    // now cannot be true (it would keep the age negative, and vision "fresh", for ever), and
    // one too old describes a scene that has moved on.
    const double capture = vision.sample.captureTime;
    if (!(capture <= in.now + config_.safety.visionMaxFuture) || !(in.now - capture <= config_.safety.visionMaxAge)) {
      in.visionBadTimestamp = true;
    } else {
      cTo_ = vision.sample.cTo;
      cTg_ = vision.sample.cTg;
      lastCapture_ = capture;
      visionUsable_ = true;
      in.visionNew = true;
    }
  }
  // Before the first sample the watchdog counts from start-up: no vision at all within
  // the stop timeout is a vision loss too.
  in.visionAge = visionUsable_ ? in.now - lastCapture_ : in.now - startTime_;
}

SafetyDecision FirmwareLoop::checkInputs(const Readings& in, const TickTiming& timing) noexcept {
  if (timing.late) ++deadlineMisses_;
  missedPeriods_ += timing.missedPeriods;
  SafetyInputs si;
  si.t = in.now - startTime_;
  si.hapticLinkOk = in.haptic.status == hal::HapticLinkStatus::kOk;
  si.deadman = in.haptic.buttons.deadman;
  si.estop = in.haptic.buttons.estop;
  si.y = in.haptic.position;
  si.hapticRoundTrip = in.haptic.roundTripDelay;
  si.drives.gripper = in.gripper.status;
  si.drives.camera = in.camera.status;
  si.driveRoundTrip = std::max(in.gripper.roundTripDelay, in.camera.roundTripDelay);
  si.qGripper = in.gripper.position;
  si.qCamera = in.camera.position;
  si.qGripperCommanded = lastGripperCommand_;
  si.qCameraCommanded = lastCameraCommand_;
  si.commandsValid = haveCommand_;
  si.visionAge = in.visionAge;
  si.visionBadTimestamp = in.visionBadTimestamp;
  si.visionUntrusted = in.visionUntrusted;
  si.consecutiveDeadlineMisses = timing.consecutiveMisses;
  // Time between ticks, on the devices' clock and as the runner counted it: a simulated
  // cell's clock advances by one period a tick whatever the host does, the runner sees the
  // periods that passed with no tick in them (a stopped process, a long preemption).
  si.sinceLastTick = std::max(in.now - previousNow_,
                              static_cast<double>(timing.missedPeriods + 1) * config_.controller.period);
  si.consecutiveWriteFailures = consecutiveWriteFailures_;
  si.telemetryLost = telemetry_ != nullptr && telemetry_->lost();
  si.targetsValid = haveCommand_;
  previousNow_ = in.now;
  const SafetyDecision decision = safety_.evaluate(si);
  // A joint position is a measurement only from a drive that reports: before its first
  // state (booting, link lost) the driver's value is a placeholder, and commands must never
  // start from it (enabling a drive at the measured joints is what keeps it from jumping).
  auto reporting = [](const hal::JointDriveState& s) {
    for (const hal::DriveStatus d : s.status) {
      if (d == hal::DriveStatus::kLinkLost) return false;
    }
    return true;
  };
  if (safety_.inputsValid() && reporting(in.gripper) && reporting(in.camera)) {
    lastGoodY_ = in.haptic.position;
    lastGoodQGripper_ = in.gripper.position;
    lastGoodQCamera_ = in.camera.position;
    if (!haveCommand_) {
      // First valid measurement: commands start where the arms are.
      controller_.reset(in.gripper.position, in.camera.position, in.haptic.position);
      lastGripperCommand_ = in.gripper.position;
      lastCameraCommand_ = in.camera.position;
      haveCommand_ = true;
    }
  }
  if (safety_.resumedThisTick()) controller_.reset(lastGoodQGripper_, lastGoodQCamera_, lastGoodY_);
  return decision;
}

void FirmwareLoop::controllerInputs(const Readings& in, const SafetyDecision& decision,
                                    ControllerInputs& ci) const noexcept {
  ci.t = in.now - startTime_;
  ci.y = lastGoodY_;
  ci.qGripper = lastGoodQGripper_;
  ci.qCamera = lastGoodQCamera_;
  // Vision is combined with the arms' forward kinematics: before the first real joint
  // measurement (haveCommand_) that would be FK of the drivers' placeholders (a CAN drive
  // answers the first SYNC), and an estimate or trajectory built on them leads the arm away.
  ci.visionNew = in.visionNew && haveCommand_;
  ci.visionUsable = haveCommand_ && visionUsable_ && in.visionAge <= config_.safety.visionFreezeAfter;
  ci.cTo = cTo_;
  ci.cTg = cTg_;
  ci.visionCaptureT = lastCapture_ - startTime_;
  ci.allow = haveCommand_ ? decision.allow : ControllerPermissions{false, false, false};
}

void FirmwareLoop::holdOrStop(const SafetyDecision& decision, ControllerOutputs& out) noexcept {
  if (!decision.commandsFlow || !haveCommand_) {
    // Stopping or stopped: the drives decelerate and hold by themselves; their targets are
    // where the arms stand, so the next enable starts from the measured configuration.
    out.qGripperCommand = lastGoodQGripper_;
    out.qCameraCommand = lastGoodQCamera_;
  }
  if (!decision.forcesEnabled) out.tau.setZero();
}

void FirmwareLoop::request(hal::JointDrives& arm, DriveRequest r) noexcept {
  switch (r) {
    case DriveRequest::kNone: return;
    case DriveRequest::kEnable: checked(arm.enable()); return;
    case DriveRequest::kQuickStop: checked(arm.quickStop()); return;
    case DriveRequest::kDisable: checked(arm.disable()); return;
    case DriveRequest::kFaultReset: checked(arm.faultReset()); return;
  }
}

void FirmwareLoop::writeOutputs(const SafetyDecision& decision, const ControllerOutputs& out) noexcept {
  request(dev_.gripperArm, decision.drives);
  request(dev_.cameraArm, decision.drives);
  // Targets go out every tick, also while stopping: on CAN they carry the controlword and
  // the SYNC that make the drives carry out the request and answer with their state.
  checked(dev_.gripperArm.writePositionTargets(out.qGripperCommand));
  checked(dev_.cameraArm.writePositionTargets(out.qCameraCommand));
  lastGripperCommand_ = out.qGripperCommand;
  lastCameraCommand_ = out.qCameraCommand;
  hal::HapticCommand force;
  force.force = out.tau;
  force.forcesEnabled = decision.forcesEnabled;
  force.setPoint = out.psi;
  checked(dev_.haptic.write(force));
  consecutiveWriteFailures_ = writeFailedThisTick_ ? consecutiveWriteFailures_ + 1 : 0;
  writeFailedThisTick_ = false;
}

TickReport FirmwareLoop::tick(const TickTiming& timing) noexcept {
  timer_.begin();
  if (!started_) start();
  Readings in;
  readInputs(in);
  timer_.mark(TickPhase::kHalRead);

  const SafetyDecision decision = checkInputs(in, timing);
  timer_.mark(TickPhase::kInputChecks);

  ControllerInputs ci;
  controllerInputs(in, decision, ci);
  ControllerOutputs out;
  controller_.step(ci, out, &timer_);

  holdOrStop(decision, out);
  safety_.guardOutputs(out, lastGripperCommand_, lastCameraCommand_, maxStep_, config_.controller.master.tau_max,
                       decision.commandsFlow);
  timer_.mark(TickPhase::kOutputChecks);

  writeOutputs(decision, out);
  timer_.mark(TickPhase::kHalWrite);

  publish(ci, out, in);
  timer_.mark(TickPhase::kTelemetry);

  TickReport report;
  report.tick = tick_++;
  report.safetyStopFired = safety_.stopFiredThisTick();
  report.fault = safety_.activeFault();
  report.phase = out.phase;
  return report;
}

void FirmwareLoop::publish(const ControllerInputs& in, const ControllerOutputs& out, const Readings& readings) noexcept {
  const ControllerTelemetry& c = controller_.telemetry();
  TelemetryRecord& r = record_;
  r.tick = tick_;
  r.t = in.t;
  r.u = c.u;
  r.lambda = {c.lambda.x(), c.lambda.y(), c.lambda.z()};
  r.lambda_u = c.lambda_u;
  r.f = {c.f.x(), c.f.y(), c.f.z()};
  r.H = c.cost.H;
  r.H_JL = c.cost.H_JL;
  r.H_S = c.cost.H_S;
  r.H_C = c.cost.H_C;
  r.H_traj = c.H_traj;
  r.q = toArray(in.qGripper);
  r.qcmd = toArray(out.qGripperCommand);
  r.qc = toArray(in.qCamera);
  for (int i = 0; i < 4; ++i) {
    r.y[static_cast<std::size_t>(i)] = in.y[i];
    r.tau[static_cast<std::size_t>(i)] = out.tau[i];
  }
  r.psi = {c.psi[0], c.psi[1], c.psi[2]};
  r.psibar = {c.psiBar[0], c.psiBar[1], c.psiBar[2]};
  r.tank = c.tank;
  const Quat q(c.gripInObject.R);
  r.grip = {c.gripInObject.p.x(), c.gripInObject.p.y(), c.gripInObject.p.z(), q.w(), q.x(), q.y(), q.z()};
  if (r.grip[3] < 0.0) {
    for (std::size_t i = 3; i < 7; ++i) r.grip[i] = -r.grip[i];
  }
  r.fault = static_cast<std::uint16_t>(safety_.activeFault());
  r.vision_age_ms = readings.visionAge * 1e3;
  r.deadline_misses = deadlineMisses_;
  r.missed_periods = missedPeriods_;
  r.img_g = {c.imageGripper.x(), c.imageGripper.y()};
  r.img_o = {c.imageObject.x(), c.imageObject.y()};
  r.img_features = {c.imageFeatures.x(), c.imageFeatures.y(), c.imageFeatures.z()};
  r.lambda_A = {c.lambdaA.x(), c.lambdaA.y(), c.lambdaA.z()};
  r.lambda_A_ang = {c.lambdaAAngular.x(), c.lambdaAAngular.y(), c.lambdaAAngular.z()};
  if (telemetry_) {
    telemetry_->push(r);
    if (safety_.stopFiredThisTick()) telemetry_->markSafetyStop(tick_);
  }
}

}  // namespace isc
