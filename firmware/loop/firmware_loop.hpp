#pragma once
// One tick of the firmware (libfranka's read → step → write), in named stages:
//   read      every HAL input (haptic device, both arms' drives, vision, clock);
//   check     the safety layer validates them and decides what may happen (permissions,
//             the drives' state request from the stop sequence);
//   step      the control law (SharedController), a pure step;
//   hold      while a stop is under way or held, the arms' targets are the measured joints
//             and the force is zero;
//   guard     outputs checked and clamped (after the hold: a stop is not a rejection);
//   write     every HAL output and state request, every result checked;
//   publish   telemetry into the shared-memory ring.
// The loop owns no thread and no timing: the real-time runner (firmware/runtime) and the
// simulators call tick() at their own pace. Everything is allocated in the constructor.
#include <cstdint>

#include "firmware/config/system_config.hpp"
#include "firmware/controller/shared_controller.hpp"
#include "firmware/loop/phase_timer.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "firmware/telemetry/telemetry_ring.hpp"
#include "hal/devices.hpp"

namespace isc {

using Devices = hal::Devices;

/// How the runner kept time up to this tick (all zero for lock-step callers).
struct TickTiming {
  int consecutiveMisses = 0;        ///< ticks in a row that ended after their deadline, up to the previous one
  std::uint64_t missedPeriods = 0;  ///< periods skipped since the previous tick (no tick ran in them)
  bool late = false;                ///< the previous tick ended after its deadline
};

/// What happened in one tick (for the runner's statistics and the simulators).
struct TickReport {
  std::uint64_t tick = 0;
  bool safetyStopFired = false;
  FaultCode fault = FaultCode::kNone;
  ControllerPhase phase = ControllerPhase::kWaitingForVision;
};

class FirmwareLoop {
 public:
  /// Builds the controller and the safety layer (throws on a bad config). telemetry may
  /// be null (no telemetry); phaseClock null disables phase timing.
  FirmwareLoop(const SystemConfig& config, Devices devices, TelemetryWriter* telemetry,
               PhaseTimer::Clock phaseClock = nullptr);

  /// Before the first tick (the first tick calls it otherwise): start time. The drives
  /// are enabled by the stop sequence once the loop holds valid targets for them.
  void start() noexcept;
  /// One tick.
  TickReport tick(const TickTiming& timing = {}) noexcept;

  /// Shutdown: the following ticks run the category 1 stop (quick stop acknowledged or
  /// bounded, then disable, force zero); shutdownComplete() once done. Keep ticking.
  void requestShutdown() noexcept;
  bool shutdownComplete() const noexcept { return safety_.shutdownComplete(); }
  /// After the last tick: the device's force off one more time, telemetry marked stopped.
  void finish() noexcept;

  const SharedController& controller() const noexcept { return controller_; }
  const SafetySupervisor& safety() const noexcept { return safety_; }
  const PhaseTimer& phases() const noexcept { return timer_; }
  const TelemetryRecord& lastRecord() const noexcept { return record_; }
  std::uint64_t ticks() const noexcept { return tick_; }
  /// Cumulative time-keeping, as telemetry shows it.
  std::uint64_t deadlineMisses() const noexcept { return deadlineMisses_; }
  std::uint64_t missedPeriods() const noexcept { return missedPeriods_; }
  /// HAL writes and requests that failed (I/O error, rejected), since start.
  std::uint64_t writeFailures() const noexcept { return writeFailures_; }

 private:
  /// This tick's HAL inputs, as read.
  struct Readings {
    double now = 0.0;
    hal::HapticState haptic;
    hal::JointDriveState gripper;
    hal::JointDriveState camera;
    bool visionNew = false;           ///< a valid, timely sample arrived
    bool visionBadTimestamp = false;  ///< a sample arrived with a capture time that cannot be true
    bool visionUntrusted = false;
    double visionAge = 0.0;           ///< s since the latest valid sample's capture (since start before one)
  };

  void readInputs(Readings& in) noexcept;
  SafetyDecision checkInputs(const Readings& in, const TickTiming& timing) noexcept;
  void controllerInputs(const Readings& in, const SafetyDecision& decision, ControllerInputs& ci) const noexcept;
  void holdOrStop(const SafetyDecision& decision, ControllerOutputs& out) noexcept;
  void writeOutputs(const SafetyDecision& decision, const ControllerOutputs& out) noexcept;
  void publish(const ControllerInputs& in, const ControllerOutputs& out, const Readings& readings) noexcept;
  /// Records a HAL result; false when it failed.
  bool checked(hal::DriveResult r) noexcept;
  bool checked(hal::HapticWriteResult r) noexcept;
  void request(hal::JointDrives& arm, DriveRequest request) noexcept;

  SystemConfig config_;
  Devices dev_;
  TelemetryWriter* telemetry_;
  SharedController controller_;
  SafetySupervisor safety_;
  PhaseTimer timer_;
  TelemetryRecord record_;

  std::uint64_t tick_ = 0;
  double startTime_ = 0.0;
  double previousNow_ = 0.0;
  bool started_ = false;
  bool haveCommand_ = false;
  bool visionUsable_ = false;
  double lastCapture_ = -1e9;
  Pose cTo_, cTg_;
  JointVector lastGripperCommand_ = JointVector::Zero();
  JointVector lastCameraCommand_ = JointVector::Zero();
  MasterVector lastGoodY_ = MasterVector::Zero();
  JointVector lastGoodQGripper_ = JointVector::Zero();
  JointVector lastGoodQCamera_ = JointVector::Zero();
  JointVector maxStep_ = JointVector::Zero();
  std::uint64_t deadlineMisses_ = 0;
  std::uint64_t missedPeriods_ = 0;
  std::uint64_t writeFailures_ = 0;
  bool writeFailedThisTick_ = false;
  int consecutiveWriteFailures_ = 0;
};

}  // namespace isc
