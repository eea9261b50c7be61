#pragma once
// The safety layer: watchdogs and limits from config, a fault record with time and
// cause, and the permissions the control step runs under. Latched faults (vision lost,
// drive faults, e-stop, deadline misses) need an explicit operator action to clear:
// the condition gone, then the deadman released and pressed again (and drive fault
// resets issued by the loop). Everything is noexcept and allocation-free.
#include <array>
#include <cstdint>

#include "firmware/controller/shared_controller.hpp"
#include "firmware/telemetry/telemetry_record.hpp"

namespace isc {

struct SafetyParameters {
  double visionFreezeAfter = 0.1;   ///< s without a new vision pose: edits and motion frozen
  double visionStopAfter = 0.5;     ///< s: safe stop of the arms (latched)
  int deadlineMissLimit = 5;        ///< consecutive missed deadlines: safe stop (latched)
  double followingError = 0.1;      ///< rad: |commanded − measured| beyond which a drive is faulted
  double jointLimitTolerance = 0.01;  ///< rad: measured joints may exceed the hard limits this much (sensor noise)
  Eigen::Matrix<double, 4, 1> deviceRange = (Eigen::Matrix<double, 4, 1>() << 0.5, 0.5, 0.5, 3.2).finished();  ///< |y| bound (m, rad)

  const char* validate() const noexcept;
};

/// One tick's view of the devices, as the loop read them.
struct SafetyInputs {
  double t = 0.0;  ///< s
  bool hapticLinkOk = false;
  bool deadman = false;
  bool estop = false;
  MasterVector y = MasterVector::Zero();
  bool drivesEnabled = false;     ///< every drive of both arms in operation enabled
  bool driveFault = false;        ///< a drive reports a fault or an emergency message
  bool driveLinkLost = false;     ///< a drive's heartbeat / state stopped arriving
  bool drivesEnabling = false;    ///< drives still being brought up (not a fault yet)
  JointVector qGripper = JointVector::Zero();
  JointVector qCamera = JointVector::Zero();
  JointVector qGripperCommanded = JointVector::Zero();  ///< last written targets (following error)
  JointVector qCameraCommanded = JointVector::Zero();
  bool commandsValid = false;     ///< the two above hold a written command
  double visionAge = 1e9;         ///< s since the capture of the latest valid vision sample
  int consecutiveDeadlineMisses = 0;
};

enum class SafetyState : std::uint8_t {
  kNormal = 0,
  kSafeStop = 1,  ///< latched: arms quick-stopped and held, force zero
};

struct FaultEvent {
  double t = 0.0;
  FaultCode code = FaultCode::kNone;
};

inline constexpr int kFaultLogCapacity = 64;

class SafetySupervisor {
 public:
  SafetySupervisor(const SafetyParameters& parameters, const JointLimits& gripperLimits, const JointLimits& cameraLimits);

  /// Evaluates this tick's inputs: returns the permissions of the control step. Inputs
  /// that fail validation are reported through inputsValid() and the fault code.
  ControllerPermissions evaluate(const SafetyInputs& in) noexcept;

  /// Checks and, where needed, corrects the step's outputs (after the step, before
  /// any write): non-finite or out-of-range commands never leave. `previous*` are the
  /// commands written last tick; maxStep the per-tick joint change allowed (rad).
  void guardOutputs(ControllerOutputs& out, const JointVector& previousGripper, const JointVector& previousCamera,
                    const JointVector& maxStep, const MasterVector& maxForce) noexcept;

  SafetyState state() const noexcept { return state_; }
  bool inputsValid() const noexcept { return inputsValid_; }
  /// The most severe fault active this tick (0 = none): the telemetry's `fault` column.
  FaultCode activeFault() const noexcept { return active_; }
  /// Whether the loop must command a quick stop this tick (entering or in safe stop).
  bool quickStopRequested() const noexcept { return state_ == SafetyState::kSafeStop; }
  /// In safe stop, the non-drive causes gone and the operator's reset gesture done: the
  /// loop should now reset and enable the drives; normal operation resumes once they are.
  bool recoveryRequested() const noexcept { return recoveryRequested_; }
  /// True on the tick a safety stop fires (the black box is dumped for it).
  bool stopFiredThisTick() const noexcept { return stopFired_; }

  /// Every fault raised so far (newest last; the oldest are dropped beyond capacity).
  int faultCount() const noexcept { return faultCount_; }
  const FaultEvent& fault(int i) const noexcept;
  /// Faults dropped from a full log.
  int droppedFaults() const noexcept { return dropped_; }

 private:
  void record(double t, FaultCode code) noexcept;

  SafetyParameters p_;
  JointLimits gripperLimits_;
  JointLimits cameraLimits_;
  SafetyState state_ = SafetyState::kNormal;
  FaultCode latchedCause_ = FaultCode::kNone;
  FaultCode active_ = FaultCode::kNone;
  bool inputsValid_ = true;
  bool stopFired_ = false;
  bool recoveryRequested_ = false;
  bool deadmanWasReleased_ = false;  ///< since the latch: the first half of the reset gesture
  std::uint32_t activeMask_ = 0;     ///< conditions active last tick (bit = FaultCode), for edge logging
  double lastT_ = 0.0;
  std::array<FaultEvent, kFaultLogCapacity> log_{};
  int faultCount_ = 0;
  int logStart_ = 0;
  int dropped_ = 0;
};

}  // namespace isc
