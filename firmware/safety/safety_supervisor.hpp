#pragma once
// The safety layer: watchdogs and limits from config, a fault record with time and
// cause, the permissions the control step runs under, and the stop sequence that takes
// the drives to a safe state (stop_sequence.hpp). Latched faults (vision lost, drive
// faults, e-stop, deadline misses, a stalled loop, persistent write failures, a long
// haptic link loss) need an explicit operator action to clear: the condition gone, then
// the deadman released and pressed again; the stop sequence then resets and re-enables
// the drives. docs/safety.md lists every fault. Everything is noexcept and allocation-free.
#include <array>
#include <cstdint>
#include <string>

#include "firmware/controller/shared_controller.hpp"
#include "firmware/safety/stop_sequence.hpp"
#include "firmware/telemetry/telemetry_record.hpp"

namespace isc {

/// s: the longest round trip allowed with the coupling computed in the firmware
/// ([haptics] coupling = "firmware"; docs/haptics.md, measured there).
inline constexpr double kMaxFirmwareCouplingRoundTrip = 0.02;

struct SafetyParameters {
  double visionFreezeAfter = 0.1;   ///< s without a new vision pose: edits and motion frozen
  double visionStopAfter = 0.5;     ///< s: safe stop of the arms (latched)
  double visionMaxFuture = 0.002;   ///< s: a capture time this far ahead of now is rejected (same clock)
  double visionMaxAge = 0.25;       ///< s: a capture time this old when it arrives is rejected
  int deadlineMissLimit = 5;        ///< consecutive late ticks: safe stop (latched)
  double stallLimit = 0.005;        ///< s between two ticks beyond which the loop stalled: safe stop (latched)
  double followingError = 0.1;      ///< rad: |commanded − measured| beyond which a drive is faulted
  double jointLimitTolerance = 0.01;  ///< rad: measured joints may exceed the hard limits this much (sensor noise)
  Eigen::Matrix<double, 4, 1> deviceRange = (Eigen::Matrix<double, 4, 1>() << 0.5, 0.5, 0.5, 3.2).finished();  ///< |y| bound (m, rad)
  double hapticLossStopAfter = 0.1;  ///< s of haptic link loss after which the stop latches (an e-stop may have gone unseen)
  /// s: a longer round trip is the fault haptic_delay: force zero, slave held. With the
  /// coupling rendered at the device passivity holds at any delay and the bound is the cue's
  /// (docs/haptics.md: 250 ms in the simulated cell's configs); with the coupling in the
  /// firmware it is passivity's, at most kMaxFirmwareCouplingRoundTrip.
  double maxHapticRoundTrip = 0.02;
  /// s: a longer round trip of a drive link that measures one (joint UDP: from the bridge's
  /// echo of the firmware's send times) is the fault drive_delay, a protective stop (latched).
  double maxDriveRoundTrip = 0.01;
  int writeFailureLimit = 3;         ///< consecutive ticks with a failed HAL write: safe stop (latched)
  StopTimeouts stop;                 ///< bounded waits of the stop sequence

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<SafetyParameters> parameters();
  /// Empty when valid, else "<key>: why" (the stop's timeouts included).
  std::string validate() const;
};

/// One tick's view of the devices and of the loop itself, as the loop read them.
struct SafetyInputs {
  double t = 0.0;  ///< s since start
  bool hapticLinkOk = false;
  bool deadman = false;
  bool estop = false;
  MasterVector y = MasterVector::Zero();
  double hapticRoundTrip = -1.0;  ///< s, < 0 while unknown
  DriveStatuses drives{};         ///< every drive of both arms
  double driveRoundTrip = -1.0;   ///< s, the longer of both arms' drive links' round trips; < 0 unknown or none (CAN)
  JointVector qGripper = JointVector::Zero();
  JointVector qCamera = JointVector::Zero();
  JointVector qGripperCommanded = JointVector::Zero();  ///< last written targets (following error)
  JointVector qCameraCommanded = JointVector::Zero();
  bool commandsValid = false;     ///< the two above hold a written command
  double visionAge = 1e9;         ///< s since the capture of the latest valid vision sample
  bool visionBadTimestamp = false;  ///< a sample was rejected this tick for its capture time
  bool visionUntrusted = false;     ///< the vision source refuses its segment (owner, truncated)
  int consecutiveDeadlineMisses = 0;
  double sinceLastTick = 0.0;       ///< s from the previous tick's start to this one's (host clock)
  int consecutiveWriteFailures = 0;  ///< ticks in a row with a failed HAL write (up to the last tick)
  bool telemetryLost = false;
  bool targetsValid = false;  ///< the loop holds targets (the measured joints) the drives may be enabled with
};

enum class SafetyState : std::uint8_t {
  kNormal = 0,
  kSafeStop = 1,  ///< latched: arms stopped (stop sequence), force zero
};

struct FaultEvent {
  double t = 0.0;
  FaultCode code = FaultCode::kNone;
};

/// What the loop does this tick, as the safety layer decided it.
struct SafetyDecision {
  ControllerPermissions allow;                ///< what the control step may do
  DriveRequest drives = DriveRequest::kNone;  ///< the state request for both arms' drives
  bool commandsFlow = true;                   ///< false: the arms' targets are held at the measured joints
  bool forcesEnabled = true;                  ///< false: the haptic device applies no force at all
};

inline constexpr int kFaultLogCapacity = 64;

class SafetySupervisor {
 public:
  SafetySupervisor(const SafetyParameters& parameters, const JointLimits& gripperLimits, const JointLimits& cameraLimits);

  /// Evaluates this tick's inputs: returns what the loop may do. Inputs that fail
  /// validation are reported through inputsValid() and the fault code.
  SafetyDecision evaluate(const SafetyInputs& in) noexcept;

  /// Shutdown (SIGTERM, end of --duration): category 1 stop, final. The next evaluate()
  /// calls run it; shutdownComplete() tells when it is done.
  void requestShutdown(double t) noexcept;
  bool shutdownComplete() const noexcept { return stop_.shutdownComplete(); }

  /// Checks and, where needed, corrects the step's outputs (after the hold, before any
  /// write): non-finite or out-of-range commands never leave. `previous*` are the
  /// commands written last tick; maxStep the per-tick joint change allowed (rad), applied
  /// only while the drives follow their targets (`armsFollow`).
  void guardOutputs(ControllerOutputs& out, const JointVector& previousGripper, const JointVector& previousCamera,
                    const JointVector& maxStep, const MasterVector& maxForce, bool armsFollow) noexcept;

  SafetyState state() const noexcept { return state_; }
  StopPhase stopPhase() const noexcept { return stop_.phase(); }
  bool inputsValid() const noexcept { return inputsValid_; }
  /// The most severe fault active this tick (0 = none): the telemetry's `fault` column.
  FaultCode activeFault() const noexcept { return active_; }
  /// The cause of the latched stop (kNone in normal operation).
  FaultCode latchedCause() const noexcept { return latchedCause_; }
  /// True on the tick a safety stop fires (the black box is dumped for it).
  bool stopFiredThisTick() const noexcept { return stopFired_; }
  /// True on the tick the arms are back in operation after a stop (the loop resets the
  /// controller's commands to the measured configuration).
  bool resumedThisTick() const noexcept { return resumed_; }

  /// Every fault raised so far (newest last; the oldest are dropped beyond capacity).
  int faultCount() const noexcept { return faultCount_; }
  const FaultEvent& fault(int i) const noexcept;
  /// Faults dropped from a full log.
  int droppedFaults() const noexcept { return dropped_; }
  /// Whether `code` was ever logged (among the retained entries).
  bool everRaised(FaultCode code) const noexcept;

 private:
  void record(double t, FaultCode code) noexcept;
  std::uint32_t conditions(const SafetyInputs& in) noexcept;

  SafetyParameters p_;
  JointLimits gripperLimits_;
  JointLimits cameraLimits_;
  StopSequence stop_;
  SafetyState state_ = SafetyState::kNormal;
  FaultCode latchedCause_ = FaultCode::kNone;
  FaultCode active_ = FaultCode::kNone;
  bool inputsValid_ = true;
  bool stopFired_ = false;
  bool resumed_ = false;
  bool recovering_ = false;
  double recoveryStarted_ = 0.0;     ///< s
  bool drivesSeenUp_ = false;        ///< every drive reported in at least once since start
  bool deadmanWasReleased_ = false;  ///< since the latch: the first half of the reset gesture
  double hapticLostSince_ = -1.0;    ///< s, < 0 while the link is up
  std::uint32_t activeMask_ = 0;     ///< conditions active last tick (bit = FaultCode), for edge logging
  double lastT_ = 0.0;
  std::array<FaultEvent, kFaultLogCapacity> log_{};
  int faultCount_ = 0;
  int logStart_ = 0;
  int dropped_ = 0;
};

}  // namespace isc
