#pragma once
// hal::JointDrives for one arm on a CANopen bus: six CiA 402 drives in cyclic
// synchronous position mode (docs/protocols.md, "CiA 402 bus").
//
// Per tick: read() drains received frames (TPDO1, heartbeat, EMCY; bounded), then
// writePositionTargets() sends one RPDO1 per drive (controlword from the requested
// state, target counts) and the SYNC that makes the drives latch them and answer.
#include <array>
#include <cstdint>

#include "drivers/can/can_transport.hpp"
#include "drivers/can/cia402.hpp"
#include "hal/clock.hpp"
#include "hal/joint_drives.hpp"

namespace isc::drivers {

/// q (rad) = direction * (counts - offset) / countsPerRad.
struct JointScaling {
  double countsPerRad = 1.0e5;  ///< encoder counts per rad at the joint (after the gear), > 0
  std::int32_t offset = 0;      ///< counts at q = 0
  int direction = 1;            ///< +1 or -1
};

struct Cia402BusConfig {
  std::array<std::uint8_t, hal::kJointsPerArm> nodeIds{1, 2, 3, 4, 5, 6};  ///< 1..127, distinct
  std::array<JointScaling, hal::kJointsPerArm> scaling{};
  double heartbeatTimeout =
      0.05;                    ///< s without a heartbeat (or a TPDO) before a drive is link-lost (> producer period)
  double cyclePeriod = 0.001;  ///< SYNC period (s): velocity = position difference / cyclePeriod
  int maxFramesPerTick = 64;   ///< receive() calls per read() at most
  /// The drives' own watchdog: start() writes each node's consumer heartbeat time (0x1016:01,
  /// SDO) for the host's heartbeat, which writePositionTargets() then produces every
  /// hostHeartbeatPeriod. 0 (default): neither (drives configured at commissioning).
  double consumerHeartbeatTime = 0.0;  ///< s, 0 or 0.001 … 65.535, > hostHeartbeatPeriod
  double hostHeartbeatPeriod = 0.01;   ///< s
  std::uint8_t hostNodeId = 0x7F;      ///< the host's heartbeat COB-ID 0x700 + this, 1..127, not a drive's
};

struct Cia402BusCounters {
  std::uint64_t framesReceived = 0;
  std::uint64_t framesSent = 0;
  std::uint64_t sendErrors = 0;
  std::uint64_t tpdoReceived = 0;
  std::uint64_t heartbeatsReceived = 0;
  std::uint64_t emcyReceived = 0;
  std::uint64_t badLength = 0;          ///< a known COB-ID with the wrong DLC: dropped
  std::uint64_t unknownFrames = 0;      ///< not from one of our nodes / not a known object
  std::uint64_t heartbeatTimeouts = 0;  ///< transitions of a drive to link lost
  std::uint64_t nmtStartsSent = 0;
  std::uint64_t ignoredFrames = 0;      ///< remote requests and error frames the transport passed up
  std::uint64_t receiveErrors = 0;      ///< receive() failures (the tick's reading stops there)
  std::uint64_t busOffEvents = 0;       ///< transitions into bus-off
  std::uint64_t sdoConfirmed = 0;       ///< consumer heartbeat time writes the drives confirmed
  std::uint64_t sdoAborted = 0;         ///< and refused (such a drive reads as faulted until confirmed)
  std::uint64_t hostHeartbeatsSent = 0;
};

class Cia402Bus final : public hal::JointDrives {
 public:
  /// Throws std::invalid_argument for a bad configuration (start-up only).
  Cia402Bus(const Cia402BusConfig& config, CanTransport& transport, const hal::Clock& clock);

  /// NMT start for every node (also re-sent by read() to a node that reports it is
  /// not operational, e.g. after a reboot).
  hal::DriveResult start() noexcept;

  hal::JointDriveState read() noexcept override;
  hal::DriveResult writePositionTargets(const JointVector& target) noexcept override;
  hal::DriveResult enable() noexcept override;
  hal::DriveResult disable() noexcept override;
  hal::DriveResult quickStop() noexcept override;
  hal::DriveResult faultReset() noexcept override;

  const Cia402BusCounters& counters() const noexcept { return counters_; }
  cia402::State driveState(std::size_t joint) const noexcept { return nodes_[joint].state; }
  /// The controller is bus-off: every drive reads as link lost until a frame arrives again.
  bool busOff() const noexcept { return busOff_; }
  std::uint16_t lastEmcyCode(std::size_t joint) const noexcept { return nodes_[joint].emcyCode; }

  double toRad(std::size_t joint, std::int32_t counts) const noexcept;
  /// False when q is not finite or out of the int32 count range.
  bool toCounts(std::size_t joint, double q, std::int32_t& counts) const noexcept;

 private:
  enum class Mode : std::uint8_t { kDisable, kEnable, kQuickStop };
  struct Node {
    cia402::State state = cia402::State::kNotReadyToSwitchOn;
    bool haveTpdo = false;
    bool heartbeatSeen = false;
    bool operational = false;
    bool linkUp = false;
    bool emcyFault = false;
    bool faultResetPending = false;
    bool consumerRefused = false;
    std::uint16_t emcyCode = 0;
    std::uint16_t lastControlword = 0;
    std::int32_t actualCounts = 0;
    std::int32_t previousCounts = 0;
    double lastHeartbeat = 0.0;
    double lastTpdo = 0.0;
    double velocity = 0.0;  // rad/s
  };

  int indexOf(std::uint32_t cobId, std::uint32_t base) const noexcept;
  void handle(const CanFrame& frame, double now) noexcept;
  std::uint16_t controlwordFor(Node& node) noexcept;
  bool sendFrame(const CanFrame& frame) noexcept;
  bool configureConsumer(std::size_t joint) noexcept;

  Cia402BusConfig config_;
  CanTransport& transport_;
  const hal::Clock& clock_;
  std::array<Node, hal::kJointsPerArm> nodes_{};
  Mode mode_ = Mode::kDisable;
  bool busOff_ = false;
  double lastHostHeartbeat_ = -1e9;
  Cia402BusCounters counters_{};
};

}  // namespace isc::drivers
