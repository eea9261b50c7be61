#pragma once
// How the arms are stopped, as a sequence of ticks that really runs (IEC 60204-1 stop
// categories, docs/safety.md):
//   category 2 (a latched protective stop: vision lost, drive fault, stall, …): quick stop
//     commanded every tick until every drive acknowledges it in its status (or a bounded
//     wait), then held there, powered, until the operator's reset gesture;
//   category 1 (the e-stop input, and every shutdown: SIGTERM, --duration, a start-up
//     failure after enabling): the same quick stop, then disable, acknowledged or bounded;
//     shutdown ends there, an e-stop can be reset like a protective stop.
// The haptic force is zero from the first tick of either. The sequence decides what each
// arm's drives are asked to do this tick; the loop carries it out through the HAL and
// checks every result. Allocation-free, noexcept.
#include <array>
#include <cstdint>

#include "control/parameters/parameter.hpp"
#include "hal/joint_drives.hpp"

namespace isc {

/// What the drives of both arms are asked for this tick.
enum class DriveRequest : std::uint8_t {
  kNone,        ///< keep the last request (sticky in every HAL implementation)
  kEnable,
  kQuickStop,
  kDisable,
  kFaultReset,  ///< then kEnable, once the faults are gone
};

enum class StopPhase : std::uint8_t {
  kRunning = 0,        ///< drives enabled (or coming up): the controller's commands go out
  kQuickStopping = 1,  ///< quick stop requested; waiting for every drive to acknowledge it
  kHolding = 2,        ///< category 2 done: quick stop active, powered, waiting for the reset
  kDisabling = 3,      ///< category 1: disable requested; waiting for every drive to acknowledge it
  kStopped = 4,        ///< category 1 done: drives disabled (shutdown complete, or e-stop held)
  kRecovering = 5,     ///< reset gesture done: fault reset, then enable; running once every drive is enabled
};

struct StopTimeouts {
  double quickStop = 0.1;  ///< s: at most this long waiting for the quick-stop acknowledgement
  double disable = 0.1;    ///< s: at most this long waiting for the disable acknowledgement

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<StopTimeouts> parameters();
};

/// Both arms' drive statuses, as read this tick.
struct DriveStatuses {
  std::array<hal::DriveStatus, hal::kJointsPerArm> gripper{};
  std::array<hal::DriveStatus, hal::kJointsPerArm> camera{};
};

class StopSequence {
 public:
  explicit StopSequence(const StopTimeouts& timeouts) noexcept : timeouts_(timeouts) {}

  /// A latched protective stop (category 2). No effect while already stopping or stopped.
  void protectiveStop(double now) noexcept;
  /// The e-stop input (category 1, resettable). Escalates a protective stop to category 1.
  void emergencyStop(double now) noexcept;
  /// Shutdown (category 1, final): escalates whatever is under way.
  void shutdown(double now) noexcept;
  /// The reset gesture after a stop whose causes are gone: fault reset, then enable.
  void recover(double now) noexcept;

  /// Advances on this tick's drive statuses; returns the request for this tick.
  /// `readyToEnable`: the loop holds valid targets (the measured joints) to give the drives,
  /// so enabling them cannot make them jump; the first enable waits for it.
  DriveRequest step(const DriveStatuses& drives, double now, bool readyToEnable) noexcept;

  StopPhase phase() const noexcept { return phase_; }
  /// The controller's arm commands may go out (the drives follow them).
  bool commandsFlow() const noexcept { return phase_ == StopPhase::kRunning; }
  /// Forces on the haptic device are allowed (not while any stop is under way or held).
  bool forcesAllowed() const noexcept { return phase_ == StopPhase::kRunning; }
  bool shutdownRequested() const noexcept { return shutdown_; }
  /// Shutdown finished: every drive disabled (acknowledged) or the disable wait ran out.
  bool shutdownComplete() const noexcept { return shutdown_ && phase_ == StopPhase::kStopped; }
  /// The last wait ended by its timeout rather than by the drives' acknowledgement.
  bool lastWaitTimedOut() const noexcept { return timedOut_; }

 private:
  void enter(StopPhase phase, double now) noexcept;

  StopTimeouts timeouts_;
  StopPhase phase_ = StopPhase::kRunning;
  bool category1_ = false;  ///< the stop under way ends disabled (e-stop, shutdown)
  bool shutdown_ = false;
  bool timedOut_ = false;
  bool requestIssued_ = false;
  bool enableAsked_ = false;  ///< recovering: the enable after the fault reset went out
  double since_ = 0.0;
};

}  // namespace isc
