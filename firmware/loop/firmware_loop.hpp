#pragma once
// One tick of the firmware (libfranka's read → step → write):
//   read every HAL input → validate (safety) → control step → check outputs → write
//   every HAL output → telemetry.
// The loop owns no thread and no timing: the real-time runner (firmware/runtime) and the
// simulators call tick() at their own pace. Everything is allocated in the constructor.
#include <cstdint>

#include "firmware/config/system_config.hpp"
#include "firmware/controller/shared_controller.hpp"
#include "firmware/loop/phase_timer.hpp"
#include "firmware/safety/safety_supervisor.hpp"
#include "firmware/telemetry/telemetry_ring.hpp"
#include "hal/clock.hpp"
#include "hal/haptic_device.hpp"
#include "hal/joint_drives.hpp"
#include "hal/vision_pose_source.hpp"

namespace isc {

struct Devices {
  hal::HapticDevice& haptic;
  hal::JointDrives& gripperArm;
  hal::JointDrives& cameraArm;
  hal::VisionPoseSource& vision;
  const hal::Clock& clock;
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

  /// Before the first tick: enable the drives (they come up over the next ticks).
  void start() noexcept;
  /// One tick. consecutiveMisses: deadlines missed in a row before this tick (runner).
  TickReport tick(int consecutiveMisses = 0) noexcept;
  /// Clean stop: zero force, quick stop then disable the drives, telemetry marked stopped.
  void stop() noexcept;

  const SharedController& controller() const noexcept { return controller_; }
  const SafetySupervisor& safety() const noexcept { return safety_; }
  const PhaseTimer& phases() const noexcept { return timer_; }
  const TelemetryRecord& lastRecord() const noexcept { return record_; }
  std::uint64_t ticks() const noexcept { return tick_; }
  /// Drive fault resets issued after a latched stop cleared.
  int faultResets() const noexcept { return faultResets_; }

 private:
  void fillRecord(const ControllerInputs& in, const ControllerOutputs& out, double visionAge) noexcept;

  SystemConfig config_;
  Devices dev_;
  TelemetryWriter* telemetry_;
  SharedController controller_;
  SafetySupervisor safety_;
  PhaseTimer timer_;
  TelemetryRecord record_;

  std::uint64_t tick_ = 0;
  double startTime_ = 0.0;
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
  bool previousSafeStop_ = false;
  int faultResets_ = 0;
};

}  // namespace isc
