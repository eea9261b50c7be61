#include "firmware/safety/safety_supervisor.hpp"

#include <cmath>

namespace isc {
namespace {

constexpr std::uint32_t bit(FaultCode c) noexcept { return 1u << static_cast<unsigned>(c); }

/// Most severe first: what the telemetry's single `fault` column shows.
constexpr FaultCode kSeverity[] = {FaultCode::kEStop,          FaultCode::kDeadlineMisses, FaultCode::kDriveFault,
                                   FaultCode::kDriveLinkLost,  FaultCode::kVisionLost,     FaultCode::kNonFiniteInput,
                                   FaultCode::kHapticLinkLost, FaultCode::kDeadmanReleased, FaultCode::kVisionStale,
                                   FaultCode::kOutputRejected};

constexpr std::uint32_t kLatching = bit(FaultCode::kEStop) | bit(FaultCode::kDeadlineMisses) |
                                    bit(FaultCode::kDriveFault) | bit(FaultCode::kDriveLinkLost) |
                                    bit(FaultCode::kVisionLost);

bool within(const JointLimits& limits, const JointVector& q, double tolerance) noexcept {
  return q.allFinite() && (q.array() >= limits.lower.array() - tolerance).all() &&
         (q.array() <= limits.upper.array() + tolerance).all();
}

}  // namespace

const char* SafetyParameters::validate() const noexcept {
  if (!(visionFreezeAfter > 0.0 && visionFreezeAfter < visionStopAfter)) {
    return "vision_freeze_ms: must be > 0 and below vision_stop_ms";
  }
  if (!(visionStopAfter < 10.0)) return "vision_stop_ms: must be below 10000";
  if (deadlineMissLimit < 1 || deadlineMissLimit > 1000) return "deadline_miss_limit: must be in [1, 1000]";
  if (!(followingError > 0.0 && followingError < 1.0)) return "following_error_rad: must be in (0, 1)";
  if (!(jointLimitTolerance >= 0.0 && jointLimitTolerance < 0.2)) return "joint_limit_tolerance_rad: must be in [0, 0.2)";
  if (!deviceRange.allFinite() || (deviceRange.array() <= 0.0).any()) return "device_range: must be > 0";
  return "";
}

SafetySupervisor::SafetySupervisor(const SafetyParameters& parameters, const JointLimits& gripperLimits,
                                   const JointLimits& cameraLimits)
    : p_(parameters), gripperLimits_(gripperLimits), cameraLimits_(cameraLimits) {}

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

ControllerPermissions SafetySupervisor::evaluate(const SafetyInputs& in) noexcept {
  stopFired_ = false;
  recoveryRequested_ = false;
  lastT_ = in.t;
  inputsValid_ = in.y.allFinite() && (in.y.cwiseAbs().array() <= p_.deviceRange.array()).all() &&
                 within(gripperLimits_, in.qGripper, p_.jointLimitTolerance) &&
                 within(cameraLimits_, in.qCamera, p_.jointLimitTolerance);
  const bool following =
      in.commandsValid && in.drivesEnabled &&
      ((in.qGripperCommanded - in.qGripper).cwiseAbs().maxCoeff() > p_.followingError ||
       (in.qCameraCommanded - in.qCamera).cwiseAbs().maxCoeff() > p_.followingError);

  std::uint32_t mask = 0;
  if (in.estop) mask |= bit(FaultCode::kEStop);
  if (in.consecutiveDeadlineMisses >= p_.deadlineMissLimit) mask |= bit(FaultCode::kDeadlineMisses);
  if (in.driveFault || following) mask |= bit(FaultCode::kDriveFault);
  if (in.driveLinkLost) mask |= bit(FaultCode::kDriveLinkLost);
  if (!(in.visionAge <= p_.visionStopAfter)) mask |= bit(FaultCode::kVisionLost);
  if (!(in.visionAge <= p_.visionFreezeAfter)) mask |= bit(FaultCode::kVisionStale);
  if (!inputsValid_) mask |= bit(FaultCode::kNonFiniteInput);
  if (!in.hapticLinkOk) mask |= bit(FaultCode::kHapticLinkLost);
  if (!in.deadman) mask |= bit(FaultCode::kDeadmanReleased);

  // Log each condition when it appears.
  const std::uint32_t rising = mask & ~activeMask_;
  for (const FaultCode c : kSeverity) {
    if (rising & bit(c)) record(in.t, c);
  }
  // guardOutputs owns the output-rejected bit (it is known only after the step); keeping it
  // here is what makes a rejection that lasts many ticks one log entry, not one per tick,
  // which would push the stop's cause out of the 64-entry log.
  activeMask_ = mask | (activeMask_ & bit(FaultCode::kOutputRejected));

  if (state_ == SafetyState::kNormal && (mask & kLatching)) {
    for (const FaultCode c : kSeverity) {
      if (mask & kLatching & bit(c)) {
        latchedCause_ = c;
        break;
      }
    }
    state_ = SafetyState::kSafeStop;
    stopFired_ = true;
    deadmanWasReleased_ = false;
  } else if (state_ == SafetyState::kSafeStop) {
    // Recovery: the causes gone, then the deadman released and pressed again; drive
    // faults are then reset by the loop (recoveryRequested), and operation resumes once
    // every drive is enabled again.
    if (!in.deadman) deadmanWasReleased_ = true;
    constexpr std::uint32_t kDriveBits = bit(FaultCode::kDriveFault) | bit(FaultCode::kDriveLinkLost);
    recoveryRequested_ = !(mask & kLatching & ~kDriveBits) && deadmanWasReleased_ && in.deadman;
    if (recoveryRequested_ && !(mask & kLatching) && in.drivesEnabled) {
      state_ = SafetyState::kNormal;
      latchedCause_ = FaultCode::kNone;
      recoveryRequested_ = false;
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

  ControllerPermissions allow;
  const bool normal = state_ == SafetyState::kNormal;
  const bool operatorPresent = in.hapticLinkOk && in.deadman && inputsValid_;
  allow.force = normal && operatorPresent;
  allow.moveArms = normal && operatorPresent && in.drivesEnabled;
  allow.edit = allow.moveArms && !(mask & bit(FaultCode::kVisionStale));
  return allow;
}

void SafetySupervisor::guardOutputs(ControllerOutputs& out, const JointVector& previousGripper,
                                    const JointVector& previousCamera, const JointVector& maxStep,
                                    const MasterVector& maxForce) noexcept {
  bool rejected = false;
  auto guardArm = [&](JointVector& q, const JointVector& previous, const JointLimits& limits) {
    if (!q.allFinite()) {
      q = previous;  // hold: a NaN never reaches a drive
      rejected = true;
      return;
    }
    const JointVector clamped =
        limits.clampSoft(q.cwiseMax(previous - maxStep).cwiseMin(previous + maxStep));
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
  if (state_ == SafetyState::kSafeStop) out.tau.setZero();
  if (rejected) {
    if (!(activeMask_ & bit(FaultCode::kOutputRejected))) record(lastT_, FaultCode::kOutputRejected);
    activeMask_ |= bit(FaultCode::kOutputRejected);
    if (active_ == FaultCode::kNone) active_ = FaultCode::kOutputRejected;
  } else {
    activeMask_ &= ~bit(FaultCode::kOutputRejected);
  }
}

}  // namespace isc
