#pragma once
// The simulated cell behind the HAL (ArduPilot SITL style: just another backend): the
// haptic master with inertia and friction (eq. 13) held by a simulated operator's hand,
// both Viper arms on position-controlled drives, the camera on the camera arm's flange
// and a simulated ViSP tracker (rate, latency, seeded noise, lost out of view). Lock-step
// on a simulated clock: the same config and script give the same run, bit for bit.
#include <array>
#include <cstdint>
#include <optional>
#include <random>

#include "control/robot/viper_model.hpp"
#include "drivers/sim/hand_script.hpp"
#include "drivers/sim/sim_haptic_device.hpp"
#include "drivers/sim/sim_joint_drives.hpp"
#include "drivers/sim/sim_vision_pose_source.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "hal/devices.hpp"

namespace isc::sim {

/// Faults a scenario injects (all off by default).
struct SimFaults {
  bool visionDropout = false;
  bool hapticLinkLoss = false;
  double hapticDelay = 0.0;  ///< s: the device's state reaches the PC this late
  bool driveFault = false;   ///< joint 1 of the gripper arm faults (latched in the drive)
};

/// What the simulated cell is made of: the arms and where they stand, the camera, the
/// object, the haptic device and the simulated tracker (the system config's [sim] values
/// and the geometry it shares with the controller; firmware/sim_setup.hpp builds it).
struct SimCellParameters {
  double period = 0.001;                  ///< s: one advance()
  std::optional<ViperModel> gripperArm;   ///< required
  std::optional<ViperModel> cameraArm;    ///< required
  Pose flangeToGripper;                   ///< the gripper (TCP) in the gripper arm's flange frame
  Pose cameraArmBase;                     ///< the camera arm's base in the gripper arm's base frame
  Pose flangeToCamera;                    ///< eMc
  JointVector gripperQ0 = JointVector::Zero();
  JointVector cameraQ0 = JointVector::Zero();
  double jointTimeConstant = 0.02;        ///< s: first-order position loop of the simulated drives
  Pose baseToObject;                      ///< the object in the gripper arm's base frame
  double visionRate = 30.0;               ///< Hz
  double visionLatency = 0.03;            ///< s
  double visionNoise = 0.0;               ///< m (and rad) standard deviation, seeded
  std::uint64_t seed = 1;
  MasterVector deviceMass = MasterVector::Constant(0.5);      ///< kg (kg m² for the rotation)
  MasterVector deviceFriction = MasterVector::Constant(2.0);  ///< N s/m (N m s/rad)
  MasterVector handStiffness = MasterVector::Constant(200.0); ///< N/m: the operator's grip
  MasterVector handDamping = MasterVector::Constant(10.0);    ///< N s/m
};

class SimCell {
 public:
  /// Throws std::invalid_argument when an arm model is missing.
  SimCell(SimCellParameters parameters, const HandScript& hand);

  hal::Devices devices() noexcept { return {haptic_, gripper_, camera_, vision_, clock_}; }
  /// Advances the world by one tick (after the firmware's tick wrote its commands).
  void advance(const SimFaults& faults) noexcept;

  double time() const noexcept { return clock_.now(); }

  /// The bench (isc-cell) puts the cell's drives behind the wires: an arm on the joint UDP
  /// link is this cell's own SimJointDrives behind a JointUdpDriveSimulator; an arm on CiA 402
  /// is a set of Cia402SimNodes (their own position loop), whose joints the cell then takes
  /// as the arm's truth for the camera and the tracker (setExternalJoints, before advance()).
  enum class Arm : std::uint8_t { gripper, camera };
  SimJointDrives& drives(Arm arm) noexcept { return arm == Arm::gripper ? gripper_ : camera_; }
  void setExternalJoints(Arm arm, const JointVector& q) noexcept;
  /// The arm's true joints (rad): its drives', or the external ones when set.
  JointVector joints(Arm arm) const noexcept;
  /// The haptic device as the cell holds it (its state; the force the last write applied).
  SimHapticDevice& haptic() noexcept { return haptic_; }
  /// The tracker's output (one new sample per camera frame, after the latency).
  SimVisionPoseSource& vision() noexcept { return vision_; }
  const JointVector& gripperJoints() const noexcept { return gripperQ_; }
  /// The measured gripper pose (base frame) and the object pose (ground truth).
  Pose gripperPose() const noexcept;
  const Pose& objectPose() const noexcept { return p_.baseToObject; }
  /// W = Σ τ·Δy: work of the device's actuators on the device (and through it the hand) (J).
  double actuatorWork() const noexcept { return actuatorWork_; }
  /// Energy the device's friction and the hand's damper dissipated (J).
  double dissipated() const noexcept { return dissipated_; }
  const MasterVector& devicePosition() const noexcept { return y_; }
  bool visionLost() const noexcept { return lost_; }

 private:
  void stepDevice(const SimFaults& faults, double dt) noexcept;
  void stepVision(const SimFaults& faults) noexcept;

  SimCellParameters p_;
  const HandScript& hand_;
  SimulatedClock clock_;
  SimHapticDevice haptic_;
  SimJointDrives gripper_;
  SimJointDrives camera_;
  SimVisionPoseSource vision_;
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
  bool externalGripper_ = false;
  bool externalCamera_ = false;
  JointVector externalGripperQ_ = JointVector::Zero();
  JointVector externalCameraQ_ = JointVector::Zero();
  /// Delayed device states for haptic_delay faults: a ring of past states.
  static constexpr int kDelayRing = 256;
  std::array<hal::HapticState, kDelayRing> delayed_{};
  int delayHead_ = 0;
};

}  // namespace isc::sim
