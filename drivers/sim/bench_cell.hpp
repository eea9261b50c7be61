#pragma once
// The physical cell, simulated, on the wire (isc-cell, docs/bench.md): the simulated cell's
// dynamics (SimCell) behind the device ends of every real protocol, in real time, so the
// firmware runs its real drivers (hal = "hardware") against it from another process:
//  - the Haption side of the Virtuose UDP link (VirtuoseDeviceSimulator): the device
//    dynamics and the scripted hand of SimCell, deadman and e-stop;
//  - per arm, CiA 402 nodes (Cia402SimNode: NMT, heartbeat producer and consumer, status
//    word, CSP, EMCY) behind CAN over UDP (cannelloni's format, UdpCanTransport), or the
//    joint UDP bridge (JointUdpDriveSimulator) in front of SimCell's own drives;
//  - the camera: SimCell's tracker, published through the vision writer library (C API)
//    with capture times on CLOCK_MONOTONIC; or, with a scene truth segment, only what the
//    camera sees (the poses at its rate, isc_scene_truth.h), for a vision process of its
//    own (isc-vision-sim --scene, isc-visp-tracker --source sim:) to publish.
// It records cell_events.jsonl (every drive state transition, link up/down, deadman and
// e-stop changes, injected faults) and cell.csv (the true joints of both arms and the
// device state, one row per period). Not real-time code: it runs beside the firmware,
// allocates at start-up only and writes its files through stdio buffers.
#include <array>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "drivers/can/cia402_bus.hpp"
#include "drivers/can/udp_can_transport.hpp"
#include "drivers/common/datagram_link.hpp"
#include "drivers/sim/cia402_sim_node.hpp"
#include "drivers/sim/joint_udp_drive_simulator.hpp"
#include "drivers/sim/scripted_hand.hpp"
#include "drivers/sim/sim_cell.hpp"
#include "drivers/sim/virtuose_device_simulator.hpp"

struct isc_vision_writer;
struct isc_scene_truth_writer;

namespace isc::sim {

/// One arm's wire at the device end.
struct BenchArmConfig {
  enum class Bus : std::uint8_t { kCia402, kJointUdp } bus = Bus::kJointUdp;
  drivers::UdpLinkConfig jointUdp;   ///< bus = jointUdp: the bridge's end (local = the PC's peer)
  bool socketCan = false;            ///< bus = cia402: on a SocketCAN interface (vcan0) instead of UDP
  std::string canInterface = "vcan0";
  drivers::UdpCanConfig canUdp;      ///< bus = cia402 over UDP: the gateway's end
  std::array<std::uint8_t, hal::kJointsPerArm> nodeIds{1, 2, 3, 4, 5, 6};
  std::array<drivers::JointScaling, hal::kJointsPerArm> scaling{};
  double heartbeatPeriod = 0.01;     ///< s: the nodes' heartbeat producer time
};

/// Faults applied at the device end (a scenario's [[fault]], docs/bench.md).
enum class BenchFaultKind : std::uint8_t {
  kHapticLinkLoss,         ///< the gateway neither sends nor reads
  kDriveFault,             ///< joint 1 of the gripper arm: EMCY 0x2310 then fault (CiA 402), or fault (joint UDP)
  kVisionDropout,          ///< the camera publishes nothing
  kHeartbeatLoss,          ///< the gripper arm's nodes fall silent (a cut cable: nothing sent, still receiving)
  kEstop,                  ///< the device's e-stop button pressed
  kVisionFutureTimestamp,  ///< capture times stamped `offset` ahead of the clock
  kDatagramLoss,           ///< a fraction `loss` of every datagram the cell sends is dropped
  kHapticDelay,            ///< the haptic link's datagrams held `delayDown` / `delayUp` (+ jitter) on the wire
  kHapticLoss,             ///< a fraction `loss` of the haptic link's datagrams dropped, each way (+ jitter)
};
const char* toString(BenchFaultKind kind) noexcept;

struct BenchFault {
  double at = 0.0;        ///< s since isc-cell started
  double duration = 0.0;  ///< s
  BenchFaultKind kind = BenchFaultKind::kVisionDropout;
  double loss = 0.0;      ///< datagramLoss, hapticLoss: fraction in [0, 1]
  double offset = 0.5;    ///< visionFutureTimestamp: s ahead
  double delayUp = 0.0;   ///< hapticDelay: s, device → PC (states)
  double delayDown = 0.0; ///< hapticDelay: s, PC → device (commands)
  double jitter = 0.0;    ///< hapticDelay, hapticLoss: s, uniform [0, jitter] more per datagram
  std::uint64_t seed = 1; ///< hapticDelay, hapticLoss: the wire's draws (the first such fault's)
};

struct BenchCellConfig {
  SimCellParameters cell;               ///< the dynamics (period = the cell's step)
  std::vector<HandWindow> hand;         ///< the scripted operator
  MasterVector travel = MasterVector::Constant(0.1);
  drivers::UdpLinkConfig haptic;        ///< the gateway's end (local = the PC's peer)
  BenchArmConfig gripperArm;
  BenchArmConfig cameraArm;
  std::string visionShm = "/isc_vision";
  std::string visionGroup;              ///< the segment's group ("" keeps the writer's)
  /// Non-empty: the camera's view goes to this scene truth segment (group visionGroup)
  /// instead, and another process is the vision writer.
  std::string sceneTruthShm;
  std::vector<BenchFault> faults;
  std::string outDir;                   ///< cell_events.jsonl, cell.csv and device.csv go here
  std::uint64_t seed = 1;               ///< datagram loss draws
};

class BenchCell {
 public:
  /// Opens every socket and the vision segment, creates the output files. `clock` is the
  /// links' time base (CLOCK_MONOTONIC); `start` its reading at t = 0. Throws
  /// std::runtime_error naming what failed (start-up only).
  BenchCell(const BenchCellConfig& config, const hal::Clock& clock, double start);
  ~BenchCell();
  BenchCell(const BenchCell&) = delete;
  BenchCell& operator=(const BenchCell&) = delete;

  /// One wake-up at t (s since start): reads every wire, advances the world by `steps`
  /// periods (more than 1 after the process was late: the world keeps real time), writes
  /// every wire, records. Returns false once an output file failed (the reason: error()).
  bool tick(double t, int steps);
  /// Writes what is buffered; false (error()) when a write failed.
  bool flush();
  const std::string& error() const noexcept { return error_; }
  /// An event the caller saw (e.g. the cell's own start and stop).
  void event(double t, const std::string& device, const std::string& what);

  /// The cell's truth at the end of a run (for summary.json).
  struct Truth {
    Pose gripper;             ///< the gripper (TCP) in the gripper arm's base frame
    Pose object;
    double actuatorWork = 0.0;  ///< J: the device's actuators on the hand (SimCell::actuatorWork)
    double dissipated = 0.0;    ///< J
    double time = 0.0;          ///< s of simulated world
    bool couplingAtDevice = false;        ///< the gateway rendered the coupling (the commands' mode)
    std::uint64_t commandsLostOnWire = 0; ///< haptic_loss: commands dropped before the gateway
    std::uint64_t statesLostOnWire = 0;   ///< haptic_loss: states dropped after it
    std::uint64_t commandsRefused = 0;    ///< commands the gateway refused for a bad value (every reason)
    double maxRoundTrip = -1.0;           ///< s: the largest the gateway measured (< 0: none)
  };
  Truth truth() const noexcept;

  std::uint64_t rowsWritten() const noexcept { return rows_; }
  std::uint64_t eventsWritten() const noexcept { return events_; }

 private:
  struct CanSide;
  struct ArmEnd {
    BenchArmConfig config;
    SimCell::Arm arm = SimCell::Arm::kGripper;
    std::string name;
    std::unique_ptr<JointUdpDriveSimulator> bridge;
    std::unique_ptr<CanSide> can;
    std::array<int, hal::kJointsPerArm> lastState{};
    bool lastLinkUp = false;
    std::uint64_t lastAccepted = 0;  // CAN: datagrams the gateway accepted, and when that last grew
    double lastAcceptedT = -1.0;
    unsigned lastHeartbeatEvents[hal::kJointsPerArm] = {};
  };

  void openArm(ArmEnd& end, const BenchArmConfig& config, SimCell::Arm arm, const std::string& name);
  bool active(BenchFaultKind kind, double t) const noexcept;
  double lossFraction(double t) const noexcept;
  void recordArm(ArmEnd& end, double t);
  void recordNodeStates(ArmEnd& end, double t);  ///< CAN arms: each node's power state change, as an event
  void writeRow(double t);
  void writeDeviceRow(double t, const MasterVector& y);
  /// The haptic wire's condition at t, each way (haptic_delay, haptic_loss: the largest of each).
  void wireCondition(double t, WireCondition& down, WireCondition& up) const noexcept;
  JointVector canJoints(const ArmEnd& end) const noexcept;

  BenchCellConfig config_;
  const hal::Clock& clock_;
  double start_;
  ScriptedHand hand_;
  SimCell cell_;
  VirtuoseDeviceSimulator haptic_;
  ArmEnd gripper_;
  ArmEnd camera_;
  isc_vision_writer* vision_ = nullptr;
  isc_scene_truth_writer* sceneTruth_ = nullptr;
  std::FILE* events_file_ = nullptr;
  std::FILE* csv_ = nullptr;
  std::FILE* device_ = nullptr;  // device.csv: the gateway's own samples of the haptic port
  std::mt19937_64 rng_;
  std::string error_;
  std::uint64_t rows_ = 0;
  std::uint64_t events_ = 0;
  // What was last recorded, to log changes only.
  bool lastHapticLink_ = false;
  bool lastDeadman_ = false;
  bool lastEstop_ = false;
  bool lastForces_ = false;
  std::vector<bool> faultActive_;
  hal::HapticVector appliedForce_ = hal::HapticVector::Zero();
  bool couplingSeen_ = false;
  double maxRoundTrip_ = -1.0;
  double lastT_ = 0.0;
};

}  // namespace isc::sim
