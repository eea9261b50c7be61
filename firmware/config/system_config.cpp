#include "firmware/config/system_config.hpp"

#include <cmath>
#include <numbers>

#include "firmware/config/declared_tables.hpp"
#include "firmware/config/robot_config.hpp"

namespace isc {
namespace embedded {
extern const char* const default_system_config;
}

namespace {

/// Roll, pitch, yaw about the fixed x, y, z axes: R = Rz(yaw) Ry(pitch) Rx(roll).
Mat3 rpyToRotation(const std::array<double, 3>& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 vec3(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }
JointVector joints(const std::array<double, 6>& a) {
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = a[static_cast<std::size_t>(i)];
  return q;
}

/// A pose from `<prefix>position_m` and `<prefix>rpy_rad` (both optional, default identity).
Pose readPose(TomlReader& r, const std::string& prefix) {
  Pose p;
  if (r.has(prefix + "position_m")) p.p = vec3(r.numbers<3>(prefix + "position_m", {-100.0, 100.0}));
  if (r.has(prefix + "rpy_rad")) p.R = rpyToRotation(r.numbers<3>(prefix + "rpy_rad", {-10.0, 10.0}));
  return p;
}

ViperModel readRobot(TomlReader& r, const std::string& directory) {
  const std::string robot = r.stringOr("robot", "embedded");
  if (robot == "embedded") return defaultViperModel();
  const std::string path = !robot.empty() && robot[0] == '/' ? robot : directory + "/" + robot;
  try {
    return loadViperModel(path);
  } catch (const ConfigError& e) {
    r.fail("robot", std::string("cannot use the robot model: ") + e.what());
  }
}

template <typename F>
void check(TomlReader& r, const std::string& key, F&& validate) {
  const std::string why = validate();
  if (!why.empty()) {
    // validate() names the parameter first ("name: why"); point the error at it.
    const auto colon = why.find(':');
    if (colon == std::string::npos) r.fail(key, why);
    const std::string name = why.substr(0, colon);
    r.fail(key.empty() ? name : key + "." + name, why.substr(colon + 2));
  }
}

void readGripperArm(TomlReader& t, const std::string& dir, ControllerConfig& c) {
  c.gripperArm.emplace(readRobot(t, dir));
  c.corrector.flangeToGripper = readPose(t, "flange_to_gripper_");
  if (t.has("max_joint_velocity_rad_s")) {
    c.gripperCommand.maxVelocity = joints(t.numbers<6>("max_joint_velocity_rad_s", {1e-3, 10.0}));
  }
  if (t.has("max_joint_acceleration_rad_s2")) {
    c.gripperCommand.maxAcceleration = joints(t.numbers<6>("max_joint_acceleration_rad_s2", {1e-3, 100.0}));
  }
}

void readCameraArm(TomlReader& t, const std::string& dir, ControllerConfig& c) {
  c.cameraArm.emplace(readRobot(t, dir));
  c.cameraArmBase = readPose(t, "base_");
  c.cameraServo.flangeToCamera = readPose(t, "flange_to_camera_");
}

void readTrajectory(TomlReader& t, SystemConfig& c) {
  TrajectoryParameters& p = c.controller.trajectory;
  readDeclaredTable(t, "trajectory", c);
  // K_H's length is n + 1, so it is read after control_points; its default fades in (i/n).
  p.operatorGains = TrajectoryParameters::linearGains(p.controlPointCount);
  if (t.has("operator_gains")) {
    const auto g = t.numbers("operator_gains", static_cast<std::size_t>(p.controlPointCount), {0.0, 1.0});
    for (std::size_t i = 0; i < g.size(); ++i) p.operatorGains[i] = g[i];
  }
  check(t, "", [&] { return p.validate(); });
}

void readCorrector(TomlReader& t, SystemConfig& c) {
  CorrectorParameters& p = c.controller.corrector;
  readDeclaredTable(t, "corrector", c);
  // Unwritten, the share per tick is the whole pass.
  if (!t.has("samples_per_tick")) p.samplesPerTick = p.samples;
}

CollisionShape readShape(TomlReader& s) {
  const std::string kind = s.choice("kind", {"sphere", "capsule", "box", "hull"});
  const std::string ownerName = s.choice("owner", {"gripper_arm", "camera_arm", "world"});
  const ShapeOwner owner = ownerName == "gripper_arm" ? ShapeOwner::kGripperArm
                           : ownerName == "camera_arm" ? ShapeOwner::kCameraArm
                                                       : ShapeOwner::kWorld;
  const int link = static_cast<int>(s.integerOr("link", 0, 0, 7));
  const Pose placement = readPose(s, "");
  const double radius = s.numberOr("radius_m", 0.0, {0.0, 5.0});
  CollisionShape shape;
  if (kind == "sphere") {
    shape = CollisionShape::sphere(owner, link, placement.p, radius);
  } else if (kind == "capsule") {
    shape = CollisionShape::capsule(owner, link, placement * vec3(s.numbers<3>("a_m", {-10.0, 10.0})),
                                    placement * vec3(s.numbers<3>("b_m", {-10.0, 10.0})), radius);
  } else if (kind == "box") {
    shape = CollisionShape::box(owner, link, placement, vec3(s.numbers<3>("half_extents_m", {0.0, 10.0})));
    shape.radius = radius;
  } else {
    std::vector<TomlReader> vertices = s.tables("vertex");
    if (vertices.size() < 4 || vertices.size() > static_cast<std::size_t>(kMaxHullVertices)) {
      s.fail("vertex", "a hull needs 4 to " + std::to_string(kMaxHullVertices) + " [[...vertex]] tables");
    }
    std::array<Vec3, kMaxHullVertices> points{};
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      points[i] = vec3(vertices[i].numbers<3>("position_m", {-10.0, 10.0}));
      vertices[i].finish();
    }
    shape = CollisionShape::hull(owner, link, placement, points.data(), static_cast<int>(vertices.size()));
    shape.radius = radius;
  }
  if (const std::string why = shape.validate(); !why.empty()) {
    const auto colon = why.find(':');
    s.fail(colon == std::string::npos ? "kind" : why.substr(0, colon), why);
  }
  s.finish();
  return shape;
}

void readCosts(TomlReader& t, SystemConfig& config) {
  CostParameters& p = config.controller.costs;
  CollisionScene& scene = config.controller.scene;
  if (t.has("joint_limits")) {
    TomlReader jl = t.table("joint_limits");
    readDeclaredTable(jl, "costs.joint_limits", config);
    jl.finish();
  }
  if (t.has("singularity")) {
    TomlReader s = t.table("singularity");
    if (s.has("form")) {
      p.singularity.barrier = s.choice("form", {"barrier", "paper"}) == "paper"
                                  ? SingularityBarrier::kPaperInverseDeterminant
                                  : SingularityBarrier::kInverseManipulability;
    }
    readDeclaredTable(s, "costs.singularity", config);
    check(s, "", [&] { return p.singularity.validate(); });
    s.finish();
  }
  if (t.has("collision")) {
    TomlReader c = t.table("collision");
    readDeclaredTable(c, "costs.collision", config);
    for (TomlReader& s : c.tables("shape")) {
      const CollisionShape shape = readShape(s);
      if (scene.shape_count >= kMaxCollisionShapes) {
        c.fail("shape", "more than " + std::to_string(kMaxCollisionShapes) + " shapes");
      }
      scene.add(shape);
    }
    c.finish();
  }
}

void readSim(TomlReader& t, SystemConfig& c) {
  SimConfig& s = c.sim;
  readDeclaredTable(t, "sim", c);
  if (s.visionLatency * s.visionRate > SimConfig::kMaxVisionFramesInFlight) {
    t.fail("vision_latency_s", "with vision_rate_hz keeps " + std::to_string(s.visionLatency * s.visionRate) +
                                   " frames in flight; at most " + std::to_string(SimConfig::kMaxVisionFramesInFlight));
  }
  s.baseToObject = readPose(t, "object_");
  s.seed = static_cast<std::uint64_t>(t.integerOr("seed", static_cast<long>(s.seed), 0, 1L << 62));
}

void readEndpoint(TomlReader& t, UdpEndpointConfig& e, const std::string& dir) {
  readParameters(t, e, UdpEndpointConfig::parameters());
  // The peer has no default: a link goes where the file says.
  e.peerAddress = t.string("peer_address");
  e.peerPort = static_cast<int>(t.integer("peer_port", 1, 65535));
  e.authKeyFile = t.stringOr("auth_key_file", "");
  if (!e.authKeyFile.empty() && e.authKeyFile[0] != '/') e.authKeyFile = dir + "/" + e.authKeyFile;
}

void readArmBus(TomlReader& t, ArmBusConfig& b, const std::string& dir) {
  b.transport = t.choice("transport", {"can", "udp"});
  if (b.transport == "can") {
    b.interface = t.string("interface");
    const auto ids = t.numbers<6>("node_ids", {1.0, 127.0});
    for (std::size_t i = 0; i < 6; ++i) {
      if (ids[i] != std::floor(ids[i])) t.fail("node_ids[" + std::to_string(i) + "]", "must be an integer");
      b.nodeIds[i] = static_cast<int>(ids[i]);
    }
    b.countsPerRad = t.numbers<6>("counts_per_rad", {1.0, 1e9});
    if (t.wants("offset_counts")) {
      const auto o = t.numbers<6>("offset_counts", {-2147483648.0, 2147483647.0});
      for (std::size_t i = 0; i < 6; ++i) b.offsetCounts[i] = static_cast<long>(o[i]);
    }
    if (t.wants("directions")) {
      const auto d = t.numbers<6>("directions", {-1.0, 1.0});
      for (std::size_t i = 0; i < 6; ++i) {
        if (d[i] != 1.0 && d[i] != -1.0) t.fail("directions[" + std::to_string(i) + "]", "must be 1 or -1");
        b.directions[i] = static_cast<int>(d[i]);
      }
    }
    b.heartbeatTimeout = t.numberOr("heartbeat_timeout_ms", b.heartbeatTimeout * 1e3, {1.0, 10000.0}) * 1e-3;
    // The drives' own watchdog on the host (docs/safety.md): their heartbeat consumer.
    b.consumerHeartbeatTime = t.numberOr("consumer_heartbeat_ms", b.consumerHeartbeatTime * 1e3, {0.0, 65535.0}) * 1e-3;
    b.hostHeartbeatPeriod = t.numberOr("host_heartbeat_ms", b.hostHeartbeatPeriod * 1e3, {1.0, 10000.0}) * 1e-3;
    b.hostNodeId = static_cast<int>(t.integerOr("host_node_id", b.hostNodeId, 1, 127));
    if (b.consumerHeartbeatTime > 0.0 && !(b.consumerHeartbeatTime > b.hostHeartbeatPeriod)) {
      t.fail("consumer_heartbeat_ms", "must be longer than host_heartbeat_ms (or 0: not configured)");
    }
    for (std::size_t i = 0; i < 6; ++i) {
      if (b.nodeIds[i] == b.hostNodeId) t.fail("host_node_id", "is a drive's node id (node_ids)");
    }
    // The bus in candump's format: recorded in memory, written after the loop.
    b.candumpFile = t.stringOr("candump_file", "");
    if (!b.candumpFile.empty() && b.candumpFile[0] != '/') b.candumpFile = dir + "/" + b.candumpFile;
    b.candumpBufferMib = static_cast<int>(t.integerOr("candump_buffer_mib", b.candumpBufferMib, 1, 1024));
    // How the frames travel: the kernel's CAN, or cannelloni's UDP datagrams to a gateway.
    TomlReader can = t.table("can");
    b.canTransport = can.choice("transport", {"socketcan", "udp"});
    if (b.canTransport == "udp") {
      // cannelloni's format has no MAC: the gateway belongs on the dedicated device network.
      b.canUdp.localAddress = can.stringOr("local_address", b.canUdp.localAddress);
      b.canUdp.localPort = static_cast<int>(can.integer("local_port", 1, 65535));
      b.canUdp.peerAddress = can.string("peer_address");
      b.canUdp.peerPort = static_cast<int>(can.integer("peer_port", 1, 65535));
      b.canUdp.linkTimeout = can.numberOr("resync_ms", b.canUdp.linkTimeout * 1e3, {1.0, 10000.0}) * 1e-3;
    }
    can.finish();
  } else {
    TomlReader u = t.table("udp");
    readEndpoint(u, b.udp, dir);
    u.finish();
  }
}

void readHardware(TomlReader& t, HardwareConfig& h, const std::string& dir) {
  TomlReader haptic = t.table("haptic");
  h.hapticBackend = haptic.choice("backend", {"udp", "virtuose_api"});
  if (h.hapticBackend == "virtuose_api") {
#ifndef ISC_HAVE_VIRTUOSE_API
    haptic.fail("backend", "\"virtuose_api\": this build has no Haption VirtuoseAPI backend (configure with "
                           "-DISC_WITH_VIRTUOSE_API=ON and VIRTUOSE_API_DIR pointing at the SDK), or use \"udp\"");
#endif
    h.virtuoseApiAddress = haptic.string("api_address");
  } else {
    readEndpoint(haptic, h.haptic, dir);
  }
  h.maxForce = haptic.numberOr("max_force_n", h.maxForce, {0.1, 100.0});
  h.maxTorque = haptic.numberOr("max_torque_nm", h.maxTorque, {0.01, 10.0});
  haptic.finish();
  for (const char* arm : {"gripper_arm", "camera_arm"}) {
    TomlReader b = t.table(arm);
    readArmBus(b, std::string(arm) == "gripper_arm" ? h.gripperArm : h.cameraArm, dir);
    b.finish();
  }
  TomlReader v = t.table("vision");
  h.visionShm = v.string("shm_name");
  h.visionAttempts = static_cast<int>(v.integerOr("max_attempts", h.visionAttempts, 1, 1000));
  // Who may write the poses the arms follow: nobody else's segment is read.
  h.visionWriterUser = v.string("writer_user");
  h.visionWriterGroup = v.string("writer_group");
  v.finish();
}

template <typename F>
void section(TomlReader& r, const char* key, F&& read) {
  if (!r.has(key)) return;
  TomlReader t = r.table(key);
  read(t);
  t.finish();
}

}  // namespace

void readSystemConfig(TomlReader& r, const std::string& dir, SystemConfig& c) {
  ControllerConfig& cc = c.controller;
  if (r.has("hal")) {
    c.hal = r.choice("hal", {"sim", "hardware"});
  } else if (r.has("hardware")) {
    // A cell's file that lost its hal line would otherwise run the simulator (the code
    // default) and exit 0: device tables say the file is meant for devices; say which.
    r.fail("hal", "missing required key: a file with a [hardware] table must say hal = \"hardware\" (or "
                  "\"sim\") itself");
  }
  cc.period = r.numberOr("period_s", cc.period, {1e-4, 0.01});
  // On the cell nothing safety-related comes from code defaults: every key of these
  // tables is written in the file, and a missing table is an error naming it.
  const bool cell = c.hal == "hardware";
  const std::string noDefaults = "hal = \"hardware\" takes no default for safety, real-time and device settings";
  for (const char* required : {"safety", "realtime", "hardware"}) {
    if (cell && !r.has(required)) r.fail(required, std::string("missing table: ") + noDefaults);
  }
  auto strictSection = [&](const char* key, auto&& read) {
    section(r, key, [&](TomlReader& t) {
      if (cell) t.requireEveryKey(noDefaults);
      read(t);
    });
  };
  strictSection("realtime", [&](TomlReader& t) { readDeclaredTable(t, "realtime", c); });
  section(r, "gripper_arm", [&](TomlReader& t) { readGripperArm(t, dir, cc); });
  section(r, "camera_arm", [&](TomlReader& t) { readCameraArm(t, dir, cc); });
  // Each table: its declared parameters, then what needs code (poses, shapes, files,
  // choices), then the struct's own validate() for what relates two parameters.
  section(r, "camera_servo", [&](TomlReader& t) { readDeclaredTable(t, "camera_servo", c); });
  section(r, "estimator", [&](TomlReader& t) { readDeclaredTable(t, "estimator", c); });
  section(r, "trajectory", [&](TomlReader& t) { readTrajectory(t, c); });
  section(r, "corrector", [&](TomlReader& t) { readCorrector(t, c); });
  section(r, "costs", [&](TomlReader& t) { readCosts(t, c); });
  section(r, "haptics", [&](TomlReader& t) {
    readDeclaredTable(t, "haptics", c);
    if (t.has("coupling")) cc.couplingAtDevice = t.choice("coupling", {"device", "firmware"}) == "device";
    check(t, "", [&] { return cc.master.validate(); });
  });
  section(r, "cue", [&](TomlReader& t) { readDeclaredTable(t, "cue", c); });
  section(r, "pspm", [&](TomlReader& t) { readDeclaredTable(t, "pspm", c); });
  strictSection("safety", [&](TomlReader& t) {
    readDeclaredTable(t, "safety", c);
    check(t, "", [&] { return c.safety.validate(); });
  });
  section(r, "telemetry", [&](TomlReader& t) {
    readDeclaredTable(t, "telemetry", c);
    c.telemetry.shmMode = static_cast<unsigned>(t.integerOr("shm_mode", c.telemetry.shmMode, 0, 0777));
    if (c.telemetry.shmMode & 0002) t.fail("shm_mode", "must not be world-writable");
  });
  section(r, "sim", [&](TomlReader& t) { readSim(t, c); });
  strictSection("hardware", [&](TomlReader& t) { readHardware(t, c.hardware, dir); });

  if (!cc.gripperArm) cc.gripperArm.emplace(defaultViperModel());
  if (!cc.cameraArm) cc.cameraArm.emplace(defaultViperModel());
  cc.costs.collision.base_T_camera_base = cc.cameraArmBase;
  check(r, "corrector", [&] { return cc.corrector.validate(); });
  check(r, "cue", [&] { return cc.cue.validate(); });
  check(r, "camera_servo", [&] { return cc.cameraServo.validate(); });
  check(r, "pspm", [&] { return cc.pspm.validate(); });
  check(r, "costs", [&] { return cc.costs.validate(); });
  // docs/haptics.md: every haptic device end renders the coupling with "device" (the simulated
  // cell, the Virtuose gateway over the UDP command's coupling mode, the VirtuoseAPI backend);
  // computed in the firmware, the coupling is passive only while the round trip stays within
  // the firmware's bound for it (enforced on the cell).
  check(r, "safety", [&] {
    // On the cell only: the simulated cell may study the firmware's coupling over a longer one.
    return cell && !cc.couplingAtDevice && c.safety.maxHapticRoundTrip > kMaxFirmwareCouplingRoundTrip + 1e-12
               ? std::string("max_haptic_round_trip_ms: at most 20 with [haptics] coupling = \"firmware\" "
                             "(the firmware's coupling is not passive over a longer round trip, docs/haptics.md)")
               : std::string();
  });
}

SystemConfig parseSystemConfig(std::string_view text, const std::string& file, const std::string& directory) {
  TomlReader reader = TomlReader::parse(text, file);
  SystemConfig config;
  config.file = file;
  config.sourceText = std::string(text);
  readSystemConfig(reader, directory, config);
  reader.finish();
  return config;
}

SystemConfig loadSystemConfig(const std::string& path) {
  return parseSystemConfig(readConfigText(path), path, directoryOf(path));
}

SystemConfig defaultSystemConfig() {
  return parseSystemConfig(embedded::default_system_config, "<embedded config/sim.toml>", ".");
}

}  // namespace isc
