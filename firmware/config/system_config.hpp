#pragma once
// The whole system configuration (TOML): loaded and validated before any device is
// enabled. Every unknown key, missing key, wrong type or out-of-range value is a
// ConfigError naming the file and the key. docs/configuration.md lists every key.
#include <array>
#include <string>

#include "firmware/config/toml_reader.hpp"
#include "firmware/controller/controller_config.hpp"
#include "firmware/safety/safety_supervisor.hpp"

namespace isc {

struct RealtimeConfig {
  bool enabled = false;           ///< mlockall, prefaulted stack, SCHED_FIFO, affinity
  int priority = 80;              ///< SCHED_FIFO priority
  int cpu = -1;                   ///< CPU to pin the loop to (-1: none)
  bool requirePreemptRt = false;  ///< production: refuse to start without PREEMPT_RT and limits
  /// With hal = "hardware" and enabled, a refused mlockall, SCHED_FIFO or affinity stops the
  /// start-up, unless this says a degraded loop is acceptable (a bench without privileges).
  bool allowRefused = false;

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<RealtimeConfig> parameters();
};

struct TelemetryConfig {
  std::string shmName = "/isc-telemetry";
  unsigned shmMode = 0640;
  std::string shmGroup;           ///< the ring's group (isc-record's), empty: the firmware's own
  double blackBoxSeconds = 10.0;  ///< ring capacity: the black box holds this much
  bool enabled = true;

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<TelemetryConfig> parameters();
};

/// Initial state of the simulated cell (hal = "sim").
struct SimConfig {
  JointVector gripperQ0 = (JointVector() << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0).finished();
  JointVector cameraQ0 = (JointVector() << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0).finished();
  Pose baseToObject;  ///< object pose in the gripper arm's base frame
  /// latency × rate at most: the simulated cell's in-flight queue holds them (sim_setup.cpp).
  static constexpr int kMaxVisionFramesInFlight = 14;
  // The simulated tracker: what the ViSP tracker measured on the experiments' views
  // (docs/vision.md, "What the simulated tracker's default noise should be").
  double visionRate = 25.0;            ///< Hz
  double visionLatency = 0.045;        ///< s, capture to arrival
  double visionPositionNoise = 0.002;  ///< m, σ per axis, seeded
  double visionAngleNoise = 0.0035;    ///< rad, σ per axis of the rotation vector, seeded
  std::uint64_t seed = 1;
  double jointTimeConstant = 0.02;  ///< s: first-order position loop of the simulated drives
  MasterVector deviceMass = MasterVector::Constant(0.5);      ///< kg (kg m² for the rotation)
  MasterVector deviceFriction = MasterVector::Constant(2.0);  ///< N s/m (N m s/rad)
  MasterVector handStiffness = MasterVector::Constant(200.0); ///< N/m: the operator's grip
  MasterVector handDamping = MasterVector::Constant(10.0);    ///< N s/m
  MasterVector deviceTravel = (MasterVector() << 0.1, 0.1, 0.1, 1.0).finished();  ///< m, rad: λ = ±1 at full travel

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<SimConfig> parameters();
};

/// One UDP peer (the Virtuose link, or a joint bridge for cells without CAN).
struct UdpEndpointConfig {
  std::string localAddress = "127.0.0.1";  ///< the interface's address to bind to (never a wildcard by default)
  int localPort = 0;
  std::string peerAddress = "127.0.0.1";
  int peerPort = 0;
  double linkTimeout = 0.05;  ///< s
  std::string authKeyFile;    ///< authenticated mode: the shared key (empty: CRC only)

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<UdpEndpointConfig> parameters();
};

/// One arm's joint bus (hal = "hardware"): CiA 402 over CAN, or the UDP joint link.
struct ArmBusConfig {
  std::string transport = "can";  ///< "can" (CiA 402) | "udp" (the joint UDP link)
  std::string interface = "can0";  ///< the CAN interface (SocketCAN), and the bus's name in candump logs
  /// How the CAN frames travel ([... .can] transport): "socketcan" (the kernel's CAN, interface)
  /// or "udp" (cannelloni's datagrams to a CAN/Ethernet gateway at canUdp's peer).
  std::string canTransport = "socketcan";
  UdpEndpointConfig canUdp;        ///< canTransport = "udp" (linkTimeout: resync_ms, the sequence's resync after silence)
  std::array<int, 6> nodeIds{1, 2, 3, 4, 5, 6};
  std::array<double, 6> countsPerRad{1e5, 1e5, 1e5, 1e5, 1e5, 1e5};
  std::array<long, 6> offsetCounts{};
  std::array<int, 6> directions{1, 1, 1, 1, 1, 1};
  double heartbeatTimeout = 0.05;  ///< s
  double consumerHeartbeatTime = 0.0;  ///< s written to the drives' 0x1016:01 at start-up (0: left as commissioned)
  double hostHeartbeatPeriod = 0.01;   ///< s between the host's heartbeats (which those consumers watch)
  int hostNodeId = 127;                ///< the host's heartbeat node id (not a drive's)
  /// The bus in candump's log format (both directions), kept in a buffer of candumpBufferMib
  /// allocated at start-up and written to this file after the loop ("": not recorded).
  std::string candumpFile;
  int candumpBufferMib = 64;
  UdpEndpointConfig udp;
};

/// The real device set (docs/deploy.md), read from [hardware].
struct HardwareConfig {
  std::string hapticBackend = "udp";  ///< "udp" (the Virtuose gateway) | "virtuose_api" (Haption's API, when built)
  UdpEndpointConfig haptic;           ///< hapticBackend = "udp"
  std::string virtuoseApiAddress;     ///< hapticBackend = "virtuose_api": "host#port"
  double maxForce = 30.0;   ///< N, clamped in the driver too
  double maxTorque = 3.0;   ///< N m
  ArmBusConfig gripperArm;
  ArmBusConfig cameraArm;
  std::string visionShm = "/isc_vision";
  int visionAttempts = 16;
  std::string visionWriterUser;   ///< the only owner accepted for the vision segment (name or uid)
  std::string visionWriterGroup;  ///< and its group (name or gid)
};

struct SystemConfig {
  std::string file;        ///< where it came from (for messages)
  std::string sourceText;  ///< the text it was parsed from (its SHA-256 is the run's provenance)
  std::string hal = "sim";
  RealtimeConfig realtime;
  ControllerConfig controller;
  SafetyParameters safety;
  TelemetryConfig telemetry;
  SimConfig sim;
  HardwareConfig hardware;
};

/// Parses a system configuration; relative robot model paths are resolved against the
/// file's directory ("embedded" selects the compiled-in Viper S850). Throws ConfigError.
SystemConfig loadSystemConfig(const std::string& path);
SystemConfig parseSystemConfig(std::string_view text, const std::string& file, const std::string& directory);
/// config/sim.toml, compiled into the binaries: the embedded default.
SystemConfig defaultSystemConfig();
/// Reads the keys of one table into `config` (used by scenario files that override
/// sections of a system config). Unknown keys are errors.
void readSystemConfig(TomlReader& reader, const std::string& directory, SystemConfig& config);

}  // namespace isc
