#include "firmware/safety/stop_sequence.hpp"

namespace isc {

ParameterList<StopTimeouts> StopTimeouts::parameters() {
  using P = StopTimeouts;
  static constexpr Parameter<P> kList[] = {
      {"quick_stop_timeout_ms", &P::quickStop, "ms", Interval::closed(1.0, 5000.0), 1e-3,
       "the stop sequence's bounded wait for the quick-stop acknowledgement"},
      {"disable_timeout_ms", &P::disable, "ms", Interval::closed(1.0, 5000.0), 1e-3,
       "and for the disable acknowledgement"},
  };
  return kList;
}
namespace {

template <typename Pred>
bool every(const DriveStatuses& d, Pred pred) noexcept {
  for (const hal::DriveStatus s : d.gripper) {
    if (!pred(s)) return false;
  }
  for (const hal::DriveStatus s : d.camera) {
    if (!pred(s)) return false;
  }
  return true;
}

/// A drive that reports quick stop, disabled or fault no longer follows a target: the
/// quick stop has taken effect. A lost link is no acknowledgement (the drive's own
/// heartbeat or command watchdog has to stop it; the wait then runs out).
bool quickStopAcknowledged(hal::DriveStatus s) noexcept {
  return s == hal::DriveStatus::kQuickStop || s == hal::DriveStatus::kDisabled || s == hal::DriveStatus::kFault;
}

bool disableAcknowledged(hal::DriveStatus s) noexcept {
  return s == hal::DriveStatus::kDisabled || s == hal::DriveStatus::kFault;
}

}  // namespace

void StopSequence::enter(StopPhase phase, double now) noexcept {
  phase_ = phase;
  since_ = now;
  requestIssued_ = false;
  enableAsked_ = false;
}

void StopSequence::protectiveStop(double now) noexcept {
  if (phase_ == StopPhase::kRunning || phase_ == StopPhase::kRecovering) {
    category1_ = false;
    enter(StopPhase::kQuickStopping, now);
  }
}

void StopSequence::emergencyStop(double now) noexcept {
  category1_ = true;
  if (phase_ == StopPhase::kHolding) {
    enter(StopPhase::kDisabling, now);  // already quick-stopped: power off now
  } else if (phase_ == StopPhase::kRunning || phase_ == StopPhase::kRecovering) {
    enter(StopPhase::kQuickStopping, now);
  }
}

void StopSequence::shutdown(double now) noexcept {
  shutdown_ = true;
  emergencyStop(now);
}

void StopSequence::recover(double now) noexcept {
  if (shutdown_) return;  // a shutdown is final
  if (phase_ == StopPhase::kHolding || phase_ == StopPhase::kStopped) {
    category1_ = false;
    timedOut_ = false;
    enter(StopPhase::kRecovering, now);
  }
}

DriveRequest StopSequence::step(const DriveStatuses& drives, double now, bool readyToEnable) noexcept {
  // Each phase asks once, on its first tick: the HAL's requests are sticky (the state
  // machines advance on the following reads and writes), and a fault reset must not be
  // repeated while it is being carried out.
  const bool first = !requestIssued_;
  requestIssued_ = true;
  const double waited = now - since_;
  switch (phase_) {
    case StopPhase::kRunning:
      if (!enableAsked_ && readyToEnable) {
        enableAsked_ = true;
        return DriveRequest::kEnable;
      }
      return DriveRequest::kNone;
    case StopPhase::kQuickStopping: {
      const bool acknowledged = every(drives, quickStopAcknowledged);
      if (!first && (acknowledged || waited >= timeouts_.quickStop)) {
        timedOut_ = !acknowledged;
        if (category1_) {
          enter(StopPhase::kDisabling, now);
          requestIssued_ = true;
          return DriveRequest::kDisable;
        }
        enter(StopPhase::kHolding, now);
        requestIssued_ = true;
        return DriveRequest::kNone;
      }
      return first ? DriveRequest::kQuickStop : DriveRequest::kNone;
    }
    case StopPhase::kHolding: return DriveRequest::kNone;
    case StopPhase::kDisabling: {
      const bool acknowledged = every(drives, disableAcknowledged);
      if (acknowledged || waited >= timeouts_.disable) {
        timedOut_ = timedOut_ || !acknowledged;
        enter(StopPhase::kStopped, now);
        requestIssued_ = true;
      }
      return first ? DriveRequest::kDisable : DriveRequest::kNone;
    }
    case StopPhase::kStopped: return DriveRequest::kNone;
    case StopPhase::kRecovering: {
      if (first) return DriveRequest::kFaultReset;
      if (every(drives, [](hal::DriveStatus s) { return s == hal::DriveStatus::kEnabled; })) {
        enter(StopPhase::kRunning, now);
        requestIssued_ = true;
        enableAsked_ = true;  // already enabled: nothing more to ask
        return DriveRequest::kNone;
      }
      // Once no drive is faulted any more, enable (once); until then the reset goes on.
      if (!enableAsked_ && every(drives, [](hal::DriveStatus s) { return s != hal::DriveStatus::kFault; })) {
        enableAsked_ = true;
        return DriveRequest::kEnable;
      }
      return DriveRequest::kNone;
    }
  }
  return DriveRequest::kNone;
}

}  // namespace isc
