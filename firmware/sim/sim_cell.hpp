#pragma once
// The simulated cell behind the HAL (ArduPilot SITL style: just another backend): the
// haptic master with inertia and friction (eq. 13) held by a simulated operator's hand,
// both Viper arms on position-controlled drives, the camera on the camera arm's flange
// and a simulated ViSP tracker (rate, latency, seeded noise, lost out of view). Lock-step
// on a simulated clock: the same config and script give the same run, bit for bit.
#include <array>
#include <cstdint>
#include <random>

#include "firmware/config/system_config.hpp"
#include "firmware/loop/firmware_loop.hpp"
#include "hal/sim/sim_haptic_device.hpp"
#include "hal/sim/sim_joint_drives.hpp"
#include "hal/sim/sim_vision_pose_source.hpp"
#include "hal/sim/simulated_clock.hpp"

namespace isc {

/// Half-angle of the simulated camera's field of view, as tan (normalised image units):
/// about 62° across. Public so the pictures of a run (isc-sim, isc-view) draw the frustum
/// the tracker uses.
inline constexpr double kSimHalfFieldOfView = 0.6;

/// The operator's intended device position (m, m, m, rad) over time; the hand pulls the
/// handle toward it through a spring-damper, so the cues really push the hand back.
class HandScript {
 public:
  virtual ~HandScript() = default;
  virtual MasterVector target(double t) const noexcept = 0;
  virtual bool deadman(double /*t*/) const noexcept { return true; }
};

/// Faults a scenario injects (all off by default).
struct SimFaults {
  bool visionDropout = false;
  bool hapticLinkLoss = false;
  double hapticDelay = 0.0;  ///< s: the device's state reaches the PC this late
  bool driveFault = false;   ///< joint 1 of the gripper arm faults (latched in the drive)
};

class SimCell {
 public:
  SimCell(const SystemConfig& config, const HandScript& hand);

  Devices devices() noexcept { return {haptic_, gripper_, camera_, vision_, clock_}; }
  /// Advances the world by one tick (after the firmware's tick wrote its commands).
  void advance(const SimFaults& faults) noexcept;

  double time() const noexcept { return clock_.now(); }
  const JointVector& gripperJoints() const noexcept { return gripperQ_; }
  /// The measured gripper pose (base frame) and the object pose (ground truth).
  Pose gripperPose() const noexcept;
  const Pose& objectPose() const noexcept { return config_.sim.baseToObject; }
  /// W = Σ τ·Δy: work of the device's actuators on the device (and through it the hand) (J).
  double actuatorWork() const noexcept { return actuatorWork_; }
  /// Energy the device's friction and the hand's damper dissipated (J).
  double dissipated() const noexcept { return dissipated_; }
  const MasterVector& devicePosition() const noexcept { return y_; }
  bool visionLost() const noexcept { return lost_; }

 private:
  void stepDevice(const SimFaults& faults, double dt) noexcept;
  void stepVision(const SimFaults& faults) noexcept;

  SystemConfig config_;
  const HandScript& hand_;
  hal::SimulatedClock clock_;
  hal::SimHapticDevice haptic_;
  hal::SimJointDrives gripper_;
  hal::SimJointDrives camera_;
  hal::SimVisionPoseSource vision_;
  std::mt19937_64 rng_;

  MasterVector y_ = MasterVector::Zero();
  MasterVector ydot_ = MasterVector::Zero();
  JointVector gripperQ_ = JointVector::Zero();
  double actuatorWork_ = 0.0;
  double dissipated_ = 0.0;
  std::uint64_t hapticSequence_ = 0;
  std::uint64_t visionSequence_ = 0;
  double nextCapture_ = 0.0;
  bool pending_ = false;
  hal::VisionSample pendingSample_{};
  double pendingRelease_ = 0.0;
  bool lost_ = false;
  bool driveFaultInjected_ = false;
  /// Delayed device states for haptic_delay faults: a ring of past states.
  static constexpr int kDelayRing = 256;
  std::array<hal::HapticState, kDelayRing> delayed_{};
  int delayHead_ = 0;
};

}  // namespace isc
