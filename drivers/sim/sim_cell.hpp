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

#include "control/haptics/device_coupling.hpp"
#include "control/robot/viper_model.hpp"
#include "drivers/sim/hand_script.hpp"
#include "drivers/sim/sim_haptic_device.hpp"
#include "drivers/sim/sim_joint_drives.hpp"
#include "drivers/sim/sim_vision_pose_source.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "hal/devices.hpp"

namespace isc::sim {

/// Half-angle of the simulated camera's field of view, as tan (normalised image units):
/// about 62° across. Public so the pictures of a run (isc-sim, isc-view) draw the frustum
/// the tracker uses.
inline constexpr double kHalfFieldOfView = 0.6;

/// Datagrams the cell's haptic link holds in flight each way, one per period: a datagram later
/// than this many periods counts as lost (512: 250 ms of delay + 50 ms of jitter at 1 kHz).
inline constexpr std::uint64_t kHapticLinkRing = 512;

/// Faults a scenario injects (all off by default). The haptic link's condition applies to
/// the datagrams sent while it holds (one each way per tick): a datagram keeps the delay it
/// was sent with, so a delay that rises by Δ is a silence of Δ, and one that falls lets the
/// newer datagrams overtake the older, which the receiver then drops as stale.
struct SimFaults {
  bool visionDropout = false;
  bool hapticLinkLoss = false;     ///< the link cut: nothing either way, the state marked lost at once
  double hapticDelayUp = 0.0;      ///< s: device → PC (states)
  double hapticDelayDown = 0.0;    ///< s: PC → device (commands)
  double hapticJitter = 0.0;       ///< s: each datagram is late by a further uniform [0, jitter]
  double hapticLoss = 0.0;         ///< fraction of datagrams dropped, each way, in [0, 1]
  std::uint64_t hapticLinkSeed = 1;///< the loss and jitter draws' seed (re-seeded when it changes)
  bool driveFault = false;         ///< joint 1 of the gripper arm faults (latched in the drive)
};

/// The device's own view of the haptic port, sampled each period (the ground truth behind
/// the link: what isc-sim writes to device.csv).
struct SimDeviceSample {
  MasterVector y = MasterVector::Zero();       ///< the handle at the start of the period (m, rad)
  MasterVector tau = MasterVector::Zero();     ///< the force applied over the period (N, N m)
  MasterVector psiBar = MasterVector::Zero();  ///< the device's ψ̄ (device rendering; else 0)
  double reservoir = 0.0;                      ///< the device's PSPM reservoir (J; device rendering)
  double work = 0.0;                           ///< W = Σ τ·Δy up to the end of the period (J)
  bool commandFresh = false;                   ///< a command was received within the link timeout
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
  double visionLatency = 0.03;            ///< s, capture to arrival (< kVisionInFlight frames)
  double visionPositionNoise = 0.0;       ///< m: σ per axis of the ideal tracker's positions (seeded)
  double visionAngleNoise = 0.0;          ///< rad: σ per axis of its rotation vectors (seeded)
  std::uint64_t seed = 1;
  MasterVector deviceMass = MasterVector::Constant(0.5);      ///< kg (kg m² for the rotation)
  MasterVector deviceFriction = MasterVector::Constant(2.0);  ///< N s/m (N m s/rad)
  MasterVector handStiffness = MasterVector::Constant(200.0); ///< N/m: the operator's grip
  MasterVector handDamping = MasterVector::Constant(10.0);    ///< N s/m
  /// Where the coupling spring and PSPM run: true, at the device on its own samples, from the
  /// commands' set-point ψ (docs/haptics.md); false, the commands' forces are applied as sent.
  bool couplingAtDevice = false;
  MasterCouplingParameters coupling;      ///< the device's coupling (couplingAtDevice)
  PspmParameters pspm;                    ///< the device's PSPM (couplingAtDevice; K_M, B_M the coupling's, T = period)
  double linkTimeout = 0.05;              ///< s: silence after which either end counts the link lost
};

/// What measures the camera's view: by default the cell's ideal tracker (the true poses,
/// `visionPositionNoise`, `visionAngleNoise`, the ideal field of view); a simulator may plug in another, run lock-step at
/// each capture (isc-sim's `[vision] source = "visp"`: the ViSP tracker on rendered images).
/// Not for the firmware's process: a tracker may allocate and take tens of ms a frame.
class SimVisionTracker {
 public:
  virtual ~SimVisionTracker() = default;
  /// The sample measured from `truth` (true cTo, cTg; captureTime and sequence set): poses and
  /// qualities; captureTime and sequence are kept as given.
  virtual hal::VisionSample measure(const hal::VisionSample& truth) = 0;
};

/// Captures a simulated tracker keeps in flight at most: latency × rate must stay below it.
inline constexpr int kVisionInFlight = 16;

class SimCell {
 public:
  /// Throws std::invalid_argument when an arm model is missing, or when the vision latency
  /// holds kVisionInFlight frames or more.
  SimCell(SimCellParameters parameters, const HandScript& hand);

  hal::Devices devices() noexcept { return {haptic_, gripper_, camera_, vision_, clock_}; }
  /// Advances the world by one tick (after the firmware's tick wrote its commands).
  void advance(const SimFaults& faults) noexcept;

  double time() const noexcept { return clock_.now(); }

  /// The bench (isc-cell) puts the cell's drives behind the wires: an arm on the joint UDP
  /// link is this cell's own SimJointDrives behind a JointUdpDriveSimulator; an arm on CiA 402
  /// is a set of Cia402SimNodes (their own position loop), whose joints the cell then takes
  /// as the arm's truth for the camera and the tracker (setExternalJoints, before advance()).
  enum class Arm : std::uint8_t { kGripper, kCamera };
  SimJointDrives& drives(Arm arm) noexcept { return arm == Arm::kGripper ? gripper_ : camera_; }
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
  /// Replaces the ideal tracker (nullptr: back to it); start-up only, kept by the caller.
  void setVisionTracker(SimVisionTracker* tracker) noexcept { tracker_ = tracker; }
  /// The device's port over the last advance().
  const SimDeviceSample& deviceSample() const noexcept { return sample_; }
  /// Datagrams the link dropped (loss), each way, since start.
  std::uint64_t commandsDropped() const noexcept { return downDropped_; }
  std::uint64_t statesDropped() const noexcept { return upDropped_; }
  /// The round trip the PC side measures (the largest of the last 64, s; < 0 before the first).
  double measuredRoundTrip() const noexcept { return roundTripMax_; }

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
  SimVisionTracker* tracker_ = nullptr;
  std::mt19937_64 rng_;

  MasterVector y_ = MasterVector::Zero();
  MasterVector ydot_ = MasterVector::Zero();
  JointVector gripperQ_ = JointVector::Zero();
  double actuatorWork_ = 0.0;
  double dissipated_ = 0.0;
  std::uint64_t hapticSequence_ = 0;
  std::uint64_t visionSequence_ = 0;
  double nextCapture_ = 0.0;
  // Captures on their way to the reader, oldest first: a latency longer than the frame period
  // keeps several in flight, as a real tracker's pipeline does.
  struct InFlightSample {
    hal::VisionSample sample;
    double release = 0.0;
  };
  std::array<InFlightSample, kVisionInFlight> inFlight_{};
  std::uint64_t inFlightReleased_ = 0;  ///< captures released (or dropped) so far
  std::uint64_t inFlightCaptured_ = 0;  ///< captures taken so far
  bool lost_ = false;
  bool driveFaultInjected_ = false;
  // The haptic link, one datagram each way per period, in flight in a ring (older ones than
  // the ring holds count as lost: 512 periods, more than the largest delay + jitter at 1 kHz).
  static constexpr std::uint64_t kLinkRing = kHapticLinkRing;
  static constexpr int kRoundTripWindow = 64;  // as the driver: the largest of the last 64
  struct CommandDatagram {
    hal::HapticCommand command;
    double sent = 0.0;
    double arrival = 0.0;
    bool lost = true;
  };
  struct StateDatagram {
    hal::HapticState state;
    double echo = -1.0;  // the send time of the newest command the device had accepted
    double arrival = 0.0;
    bool lost = true;
  };
  double linkDraw() noexcept;  // uniform [0, 1) from the link's generator
  void sendCommand(const SimFaults& faults, double t) noexcept;
  void receiveCommand(double t) noexcept;
  void sendState(const SimFaults& faults, const hal::HapticState& state, double t) noexcept;
  void receiveState(double t) noexcept;

  std::array<CommandDatagram, kLinkRing> down_{};
  std::array<StateDatagram, kLinkRing> up_{};
  std::uint64_t downSent_ = 0, downAccepted_ = 0, upSent_ = 0, upAccepted_ = 0;
  std::uint64_t downDropped_ = 0, upDropped_ = 0;
  std::mt19937_64 linkRng_{1};
  std::uint64_t linkSeed_ = 1;
  hal::HapticCommand deviceCommand_{};  // the newest command the device accepted
  double deviceCommandSent_ = -1.0;     // its send time (echoed), < 0: none yet
  double deviceCommandAccepted_ = -1.0; // when the device accepted it
  double stateAccepted_ = 0.0;          // when the PC side last accepted a state
  std::array<double, kRoundTripWindow> roundTrips_{};
  int roundTripHead_ = 0, roundTripCount_ = 0;
  double roundTripMax_ = -1.0;
  DeviceCoupling deviceCoupling_;
  SimDeviceSample sample_;
  bool externalGripper_ = false;
  bool externalCamera_ = false;
  JointVector externalGripperQ_ = JointVector::Zero();
  JointVector externalCameraQ_ = JointVector::Zero();
};

}  // namespace isc::sim
