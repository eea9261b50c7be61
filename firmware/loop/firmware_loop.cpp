#include "firmware/loop/firmware_loop.hpp"

#include <algorithm>

namespace isc {
namespace {

bool anyStatus(const hal::JointDriveState& s, hal::DriveStatus status) noexcept {
  return std::any_of(s.status.begin(), s.status.end(), [status](hal::DriveStatus d) { return d == status; });
}

std::array<double, 6> toArray(const JointVector& q) noexcept {
  return {q[0], q[1], q[2], q[3], q[4], q[5]};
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
  if (const char* why = config_.safety.validate(); why[0] != '\0') throw std::invalid_argument(std::string("safety.") + why);
  const double dt = config_.controller.period;
  // A command may move each joint by at most its velocity limit per tick (plus rounding).
  maxStep_ = config_.controller.gripperCommand.maxVelocity.cwiseMax(
                 JointVector::Constant(config_.controller.cameraServo.maxJointSpeed)) * dt * (1.0 + 1e-9);
}

void FirmwareLoop::start() noexcept {
  dev_.gripperArm.enable();
  dev_.cameraArm.enable();
  startTime_ = dev_.clock.now();
  started_ = true;
}

void FirmwareLoop::stop() noexcept {
  hal::HapticCommand zero;
  dev_.haptic.write(zero);
  dev_.gripperArm.quickStop();
  dev_.cameraArm.quickStop();
  dev_.gripperArm.disable();
  dev_.cameraArm.disable();
  if (telemetry_) telemetry_->markStopped();
}

TickReport FirmwareLoop::tick(int consecutiveMisses) noexcept {
  timer_.begin();
  const double now = dev_.clock.now();
  if (!started_) start();
  const hal::HapticState haptic = dev_.haptic.read();
  const hal::JointDriveState gripper = dev_.gripperArm.read();
  const hal::JointDriveState camera = dev_.cameraArm.read();
  const hal::VisionReading vision = dev_.vision.latest();
  timer_.mark(TickPhase::kHalRead);

  bool visionNew = false;
  if (vision.status == hal::VisionReadStatus::newSample && vision.sample.cToQuality != hal::PoseQuality::lost &&
      vision.sample.cTgQuality != hal::PoseQuality::lost) {
    cTo_ = vision.sample.cTo;
    cTg_ = vision.sample.cTg;
    lastCapture_ = vision.sample.captureTime;
    visionUsable_ = true;
    visionNew = true;
  }
  // Before the first sample the watchdog counts from start-up: no vision at all within
  // the stop timeout is a vision loss too.
  const double visionAge = visionUsable_ ? now - lastCapture_ : now - startTime_;

  const bool drivesEnabled = gripper.allEnabled() && camera.allEnabled();
  SafetyInputs si;
  si.t = now - startTime_;
  si.hapticLinkOk = haptic.status == hal::HapticLinkStatus::ok;
  si.deadman = haptic.buttons.deadman;
  si.estop = haptic.buttons.estop;
  si.y = haptic.position;
  si.drivesEnabled = drivesEnabled;
  si.driveFault = anyStatus(gripper, hal::DriveStatus::fault) || anyStatus(camera, hal::DriveStatus::fault);
  si.driveLinkLost = anyStatus(gripper, hal::DriveStatus::linkLost) || anyStatus(camera, hal::DriveStatus::linkLost);
  si.qGripper = gripper.position;
  si.qCamera = camera.position;
  si.qGripperCommanded = lastGripperCommand_;
  si.qCameraCommanded = lastCameraCommand_;
  si.commandsValid = haveCommand_;
  si.visionAge = visionAge;
  si.consecutiveDeadlineMisses = consecutiveMisses;
  const ControllerPermissions allow = safety_.evaluate(si);
  if (safety_.inputsValid()) {
    lastGoodY_ = haptic.position;
    lastGoodQGripper_ = gripper.position;
    lastGoodQCamera_ = camera.position;
  }
  if (!haveCommand_ && safety_.inputsValid()) {
    // First valid measurement: commands start where the arms are.
    controller_.reset(gripper.position, camera.position, haptic.position);
    lastGripperCommand_ = gripper.position;
    lastCameraCommand_ = camera.position;
    haveCommand_ = true;
  }
  timer_.mark(TickPhase::kInputChecks);

  ControllerInputs in;
  in.t = si.t;
  in.y = lastGoodY_;
  in.qGripper = lastGoodQGripper_;
  in.qCamera = lastGoodQCamera_;
  in.visionNew = visionNew;
  in.visionUsable = visionUsable_ && visionAge <= config_.safety.visionFreezeAfter;
  in.cTo = cTo_;
  in.cTg = cTg_;
  in.allow = haveCommand_ ? allow : ControllerPermissions{false, false, false};
  ControllerOutputs out;
  controller_.step(in, out, &timer_);

  safety_.guardOutputs(out, lastGripperCommand_, lastCameraCommand_, maxStep_, config_.controller.master.tau_max);
  timer_.mark(TickPhase::kOutputChecks);

  const bool safeStop = safety_.quickStopRequested();
  if (safeStop) {
    if (!previousSafeStop_) {
      dev_.gripperArm.quickStop();
      dev_.cameraArm.quickStop();
    }
    if (safety_.recoveryRequested()) {
      dev_.gripperArm.faultReset();
      dev_.cameraArm.faultReset();
      dev_.gripperArm.enable();
      dev_.cameraArm.enable();
      ++faultResets_;
    }
    // Held where they stand: the next enable starts from the measured configuration.
    out.qGripperCommand = lastGoodQGripper_;
    out.qCameraCommand = lastGoodQCamera_;
  } else if (previousSafeStop_) {
    controller_.reset(lastGoodQGripper_, lastGoodQCamera_, lastGoodY_);
    out.qGripperCommand = lastGoodQGripper_;
    out.qCameraCommand = lastGoodQCamera_;
  }
  previousSafeStop_ = safeStop;
  if (haveCommand_) {
    dev_.gripperArm.writePositionTargets(out.qGripperCommand);
    dev_.cameraArm.writePositionTargets(out.qCameraCommand);
    lastGripperCommand_ = out.qGripperCommand;
    lastCameraCommand_ = out.qCameraCommand;
  }
  hal::HapticCommand force;
  force.force = out.tau;
  dev_.haptic.write(force);
  timer_.mark(TickPhase::kHalWrite);

  fillRecord(in, out, visionAge);
  if (telemetry_) {
    telemetry_->push(record_);
    if (safety_.stopFiredThisTick()) telemetry_->markSafetyStop(tick_);
  }
  timer_.mark(TickPhase::kTelemetry);

  TickReport report;
  report.tick = tick_++;
  report.safetyStopFired = safety_.stopFiredThisTick();
  report.fault = safety_.activeFault();
  report.phase = out.phase;
  return report;
}

void FirmwareLoop::fillRecord(const ControllerInputs& in, const ControllerOutputs& out, double visionAge) noexcept {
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
  r.vision_age_ms = visionAge * 1e3;
}

}  // namespace isc
