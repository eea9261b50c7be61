#include "firmware/safety/safety_supervisor.hpp"

#include <cmath>

namespace isc {
namespace {

constexpr std::uint32_t bit(FaultCode c) noexcept { return 1u << static_cast<unsigned>(c); }
static_assert(kFaultCodeCount <= 32, "the condition masks are 32 bits wide");

/// Most severe first: what the telemetry's single `fault` column shows.
constexpr FaultCode kSeverity[] = {
    FaultCode::kEStop,          FaultCode::kLoopStall,       FaultCode::kDeadlineMisses,
    FaultCode::kDriveFault,     FaultCode::kDriveLinkLost,   FaultCode::kDriveDelay,
    FaultCode::kWriteFailed,
    FaultCode::kVisionLost,     FaultCode::kHapticLinkLost,  FaultCode::kNonFiniteInput,
    FaultCode::kHapticDelay,    FaultCode::kVisionUntrusted, FaultCode::kVisionBadTimestamp,
    FaultCode::kDeadmanReleased, FaultCode::kVisionStale,    FaultCode::kOutputRejected,
    FaultCode::kTelemetryLost};

/// Conditions that latch whenever they appear; kWriteFailed and kHapticLinkLost latch
/// only when they last (SafetyParameters), see evaluate().
constexpr std::uint32_t kAlwaysLatching = bit(FaultCode::kEStop) | bit(FaultCode::kLoopStall) |
                                          bit(FaultCode::kDeadlineMisses) | bit(FaultCode::kDriveFault) |
                                          bit(FaultCode::kDriveLinkLost) | bit(FaultCode::kDriveDelay) |
                                          bit(FaultCode::kVisionLost);
/// Causes the stop sequence itself clears (fault reset of the drives, bringing them up again).
constexpr std::uint32_t kDriveBits = bit(FaultCode::kDriveFault) | bit(FaultCode::kDriveLinkLost);

/// The drives are brought up over the first ticks (CAN nodes boot, the first state
/// datagrams arrive): a drive not heard from yet is not lost until this long after start.
constexpr double kDriveStartupGrace = 2.0;  // s
/// A recovery (fault reset, enable) that has not brought every drive up by then is given
/// up: the arms stay stopped and the operator repeats the reset gesture.
constexpr double kRecoveryTimeout = 2.0;  // s

bool within(const JointLimits& limits, const JointVector& q, double tolerance) noexcept {
  return q.allFinite() && (q.array() >= limits.lower.array() - tolerance).all() &&
         (q.array() <= limits.upper.array() + tolerance).all();
}

template <typename Pred>
bool anyDrive(const DriveStatuses& d, Pred pred) noexcept {
  for (const hal::DriveStatus s : d.gripper) {
    if (pred(s)) return true;
  }
  for (const hal::DriveStatus s : d.camera) {
    if (pred(s)) return true;
  }
  return false;
}

}  // namespace

ParameterList<SafetyParameters> SafetyParameters::parameters() {
  using P = SafetyParameters;
  static constexpr double kMs = 1e-3;
  static constexpr Parameter<P> kList[] = {
      {"vision_freeze_ms", &P::visionFreezeAfter, "ms", Interval::closed(1.0, 10000.0), kMs,
       "without a new vision pose this long: edits and motion frozen (below vision_stop_ms)"},
      {"vision_stop_ms", &P::visionStopAfter, "ms", Interval::openMax(1.0, 10000.0), kMs,
       "without a new vision pose this long: safe stop of the arms (latched)"},
      {"vision_max_future_ms", &P::visionMaxFuture, "ms", Interval::closed(0.0, 100.0), kMs,
       "a capture time further ahead of now is rejected (the same clock)"},
      {"vision_max_age_ms", &P::visionMaxAge, "ms", Interval::closed(1.0, 10000.0), kMs,
       "a capture time older than this on arrival is rejected (at most vision_stop_ms)"},
      {"deadline_miss_limit", &P::deadlineMissLimit, "", Interval::closed(1, 1000), 1.0, "late ticks in a row that stop the arms (latched)"},
      {"stall_limit_ms", &P::stallLimit, "ms", Interval::closed(0.1, 1000.0), kMs,
       "time between two ticks beyond which the loop stalled: safe stop (latched)"},
      {"following_error_rad", &P::followingError, "rad", Interval::closed(1e-4, 0.999), 1.0,
       "|commanded − measured| beyond which a drive is faulted"},
      {"joint_limit_tolerance_rad", &P::jointLimitTolerance, "rad", Interval::closed(0.0, 0.199), 1.0,
       "how far measured joints may exceed the hard limits (sensor noise)"},
      {"device_range", &P::deviceRange, "m ×3, rad", Interval::closed(1e-3, 10.0), 1.0, "|y| bound of the haptic device on its 4 DOFs"},
      {"haptic_loss_stop_ms", &P::hapticLossStopAfter, "ms", Interval::closed(1.0, 10000.0), kMs,
       "a haptic link loss this long latches a stop (an e-stop may have gone unseen)"},
      {"max_haptic_round_trip_ms", &P::maxHapticRoundTrip, "ms", Interval::closed(0.1, 1000.0), kMs,
       "a longer round trip of the haptic link zeroes the force and holds the arm"},
      {"max_drive_round_trip_ms", &P::maxDriveRoundTrip, "ms", Interval::closed(0.1, 1000.0), kMs,
       "a longer round trip of a joint-UDP drive link is a safe stop (latched): its drives follow late"},
      {"write_failure_limit", &P::writeFailureLimit, "", Interval::closed(1, 1000), 1.0,
       "ticks in a row with a failed HAL write that stop the arms (latched)"},
  };
  return kList;
}

std::string SafetyParameters::validate() const {
  if (std::string why = checkRanges(*this, parameters()); !why.empty()) return why;
  if (std::string why = checkRanges(stop, StopTimeouts::parameters()); !why.empty()) return why;
  if (!(visionFreezeAfter < visionStopAfter)) return "vision_freeze_ms: must be below vision_stop_ms";
  if (!(visionMaxAge <= visionStopAfter)) return "vision_max_age_ms: must be at most vision_stop_ms";
  return "";
}

SafetySupervisor::SafetySupervisor(const SafetyParameters& parameters, const JointLimits& gripperLimits,
                                   const JointLimits& cameraLimits)
    : p_(parameters), gripperLimits_(gripperLimits), cameraLimits_(cameraLimits), stop_(parameters.stop) {}

void SafetySupervisor::record(double t, FaultCode code) noexcept {
  if (faultCount_ - logStart_ == kFaultLogCapacity) {
    ++logStart_;  // drop the oldest: the newest faults matter most after a stop
    ++dropped_;
  }
  log_[static_cast<std::size_t>(faultCount_ % kFaultLogCapacity)] = FaultEvent{t, code};
  ++faultCount_;
}

const FaultEvent& SafetySupervisor::fault(int i) const noexcept {
  return log_[static_cast<std::size_t>((logStart_ + i) % kFaultLogCapacity)];
}

bool SafetySupervisor::everRaised(FaultCode code) const noexcept {
  for (int i = 0; i < faultCount_ - logStart_; ++i) {
    if (fault(i).code == code) return true;
  }
  return false;
}

void SafetySupervisor::requestShutdown(double t) noexcept { stop_.shutdown(t); }

std::uint32_t SafetySupervisor::conditions(const SafetyInputs& in) noexcept {
  inputsValid_ = in.y.allFinite() && (in.y.cwiseAbs().array() <= p_.deviceRange.array()).all() &&
                 within(gripperLimits_, in.qGripper, p_.jointLimitTolerance) &&
                 within(cameraLimits_, in.qCamera, p_.jointLimitTolerance);
  const bool drivesEnabled = !anyDrive(in.drives, [](hal::DriveStatus s) { return s != hal::DriveStatus::kEnabled; });
  const bool following =
      in.commandsValid && drivesEnabled && stop_.commandsFlow() &&
      ((in.qGripperCommanded - in.qGripper).cwiseAbs().maxCoeff() > p_.followingError ||
       (in.qCameraCommanded - in.qCamera).cwiseAbs().maxCoeff() > p_.followingError);
  const bool linkLost = anyDrive(in.drives, [](hal::DriveStatus s) { return s == hal::DriveStatus::kLinkLost; });

  std::uint32_t mask = 0;
  if (in.estop) mask |= bit(FaultCode::kEStop);
  if (in.sinceLastTick > p_.stallLimit) mask |= bit(FaultCode::kLoopStall);
  if (in.consecutiveDeadlineMisses >= p_.deadlineMissLimit) mask |= bit(FaultCode::kDeadlineMisses);
  if (anyDrive(in.drives, [](hal::DriveStatus s) { return s == hal::DriveStatus::kFault; }) || following) {
    mask |= bit(FaultCode::kDriveFault);
  }
  if (!linkLost) drivesSeenUp_ = true;
  if (linkLost && (drivesSeenUp_ || in.t > kDriveStartupGrace)) mask |= bit(FaultCode::kDriveLinkLost);
  if (in.consecutiveWriteFailures > 0) mask |= bit(FaultCode::kWriteFailed);
  if (!(in.visionAge <= p_.visionStopAfter)) mask |= bit(FaultCode::kVisionLost);
  if (!(in.visionAge <= p_.visionFreezeAfter)) mask |= bit(FaultCode::kVisionStale);
  if (in.visionBadTimestamp) mask |= bit(FaultCode::kVisionBadTimestamp);
  if (in.visionUntrusted) mask |= bit(FaultCode::kVisionUntrusted);
  if (!inputsValid_) mask |= bit(FaultCode::kNonFiniteInput);
  if (!in.hapticLinkOk) mask |= bit(FaultCode::kHapticLinkLost);
  if (in.hapticLinkOk && in.hapticRoundTrip > p_.maxHapticRoundTrip) mask |= bit(FaultCode::kHapticDelay);
  // A drive link's round trip (joint UDP; CAN has none, < 0): targets that reach the drives
  // late are followed late, whatever the following-error bound says. Only while the link is
  // up: a lost one is drive_link_lost, and its last estimate is stale.
  if (!linkLost && in.driveRoundTrip > p_.maxDriveRoundTrip) mask |= bit(FaultCode::kDriveDelay);
  if (!in.deadman) mask |= bit(FaultCode::kDeadmanReleased);
  if (in.telemetryLost) mask |= bit(FaultCode::kTelemetryLost);
  return mask;
}

SafetyDecision SafetySupervisor::evaluate(const SafetyInputs& in) noexcept {
  stopFired_ = false;
  resumed_ = false;
  lastT_ = in.t;
  const std::uint32_t mask = conditions(in);

  // Log each condition when it appears.
  const std::uint32_t rising = mask & ~activeMask_;
  for (const FaultCode c : kSeverity) {
    if (rising & bit(c)) record(in.t, c);
  }
  // guardOutputs owns the output-rejected bit (it is known only after the step); keeping it
  // here is what makes a rejection that lasts many ticks one log entry, not one per tick,
  // which would push the stop's cause out of the 64-entry log.
  activeMask_ = mask | (activeMask_ & bit(FaultCode::kOutputRejected));

  // What latches: the always-latching conditions; a write failure that persists; a haptic
  // link loss that lasts (the e-stop bit travels in the device's datagrams: during a long
  // loss a pressed e-stop would go unseen, so the stop cannot wait for the link to return).
  if (mask & bit(FaultCode::kHapticLinkLost)) {
    if (hapticLostSince_ < 0.0) hapticLostSince_ = in.t;
  } else {
    hapticLostSince_ = -1.0;
  }
  std::uint32_t latching = mask & kAlwaysLatching;
  if (in.consecutiveWriteFailures >= p_.writeFailureLimit) latching |= bit(FaultCode::kWriteFailed);
  if (hapticLostSince_ >= 0.0 && in.t - hapticLostSince_ >= p_.hapticLossStopAfter) {
    latching |= bit(FaultCode::kHapticLinkLost);
  }
  // While a recovery brings the drives back, their own faults are being reset: not new.
  if (recovering_) latching &= ~kDriveBits;

  if (latching != 0 && (state_ == SafetyState::kNormal || recovering_)) {
    for (const FaultCode c : kSeverity) {
      if (latching & bit(c)) {
        latchedCause_ = c;
        break;
      }
    }
    state_ = SafetyState::kSafeStop;
    stopFired_ = true;
    recovering_ = false;
    deadmanWasReleased_ = false;
    stop_.protectiveStop(in.t);
  }
  if (latching & bit(FaultCode::kEStop)) stop_.emergencyStop(in.t);  // category 1, also from a held stop

  if (state_ == SafetyState::kSafeStop) {
    // Recovery: the causes gone, then the deadman released and pressed again; the stop
    // sequence then resets the drives' faults and enables them, and operation resumes
    // once every drive is enabled again.
    if (!in.deadman) deadmanWasReleased_ = true;
    const bool causesGone = (latching & ~kDriveBits) == 0;
    if (!recovering_ && causesGone && deadmanWasReleased_ && in.deadman &&
        (stop_.phase() == StopPhase::kHolding || stop_.phase() == StopPhase::kStopped)) {
      stop_.recover(in.t);
      recovering_ = stop_.phase() == StopPhase::kRecovering;
      recoveryStarted_ = in.t;
    }
  }

  SafetyDecision d;
  d.drives = stop_.step(in.drives, in.t, in.targetsValid);
  if (recovering_) {
    if (stop_.phase() == StopPhase::kRunning) {
      state_ = SafetyState::kNormal;
      latchedCause_ = FaultCode::kNone;
      recovering_ = false;
      resumed_ = true;
    } else if (in.t - recoveryStarted_ > kRecoveryTimeout) {
      stop_.protectiveStop(in.t);
      recovering_ = false;
      deadmanWasReleased_ = false;
    }
  }

  active_ = state_ == SafetyState::kSafeStop ? latchedCause_ : FaultCode::kNone;
  if (active_ == FaultCode::kNone) {
    for (const FaultCode c : kSeverity) {
      if (mask & bit(c)) {
        active_ = c;
        break;
      }
    }
  }

  const bool drivesEnabled = !anyDrive(in.drives, [](hal::DriveStatus s) { return s != hal::DriveStatus::kEnabled; });
  const bool normal = state_ == SafetyState::kNormal && stop_.commandsFlow();
  const bool operatorPresent = in.hapticLinkOk && in.deadman && inputsValid_ && !(mask & bit(FaultCode::kHapticDelay));
  d.allow.force = normal && operatorPresent;
  d.allow.moveArms = normal && operatorPresent && drivesEnabled;
  d.allow.edit = d.allow.moveArms && !(mask & bit(FaultCode::kVisionStale));
  d.commandsFlow = stop_.commandsFlow();
  d.forcesEnabled = d.allow.force && stop_.forcesAllowed();
  return d;
}

void SafetySupervisor::guardOutputs(ControllerOutputs& out, const JointVector& previousGripper,
                                    const JointVector& previousCamera, const JointVector& maxStep,
                                    const MasterVector& maxForce, bool armsFollow) noexcept {
  bool rejected = false;
  auto guardArm = [&](JointVector& q, const JointVector& previous, const JointLimits& limits) {
    if (!q.allFinite()) {
      q = previous;  // hold: a NaN never reaches a drive
      rejected = true;
      return;
    }
    // A drive that does not follow (quick stop, disabled) ignores its target: the held
    // target (the measured joints) may differ from the last one sent by more than a step.
    const JointVector stepped = armsFollow ? JointVector(q.cwiseMax(previous - maxStep).cwiseMin(previous + maxStep)) : q;
    const JointVector clamped = limits.clampSoft(stepped);
    if (clamped != q) rejected = true;
    q = clamped;
  };
  guardArm(out.qGripperCommand, previousGripper, gripperLimits_);
  guardArm(out.qCameraCommand, previousCamera, cameraLimits_);
  if (!out.tau.allFinite()) {
    out.tau.setZero();
    rejected = true;
  } else {
    const MasterVector clamped = out.tau.cwiseMax(-maxForce).cwiseMin(maxForce);
    if (clamped != out.tau) rejected = true;
    out.tau = clamped;
  }
  if (rejected) {
    if (!(activeMask_ & bit(FaultCode::kOutputRejected))) record(lastT_, FaultCode::kOutputRejected);
    activeMask_ |= bit(FaultCode::kOutputRejected);
    if (active_ == FaultCode::kNone) active_ = FaultCode::kOutputRejected;
  } else {
    activeMask_ &= ~bit(FaultCode::kOutputRejected);
  }
}

}  // namespace isc
