#include "tools/sim/scenario.hpp"

#include <cmath>
#include <numbers>

namespace isc {
namespace {

Mat3 rpy(const std::array<double, 3>& a) {
  return (Eigen::AngleAxisd(a[2], Vec3::UnitZ()) * Eigen::AngleAxisd(a[1], Vec3::UnitY()) *
          Eigen::AngleAxisd(a[0], Vec3::UnitX()))
      .toRotationMatrix();
}

JointVector joints(const std::array<double, 6>& a) {
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = a[static_cast<std::size_t>(i)];
  return q;
}

void readScenario(TomlReader& r, const std::string& directory, Scenario& s) {
  s.duration = r.number("duration_s", {1e-3, 86400.0});
  if (r.has("system")) {
    const std::string system = r.string("system");
    const std::string path = !system.empty() && system[0] == '/' ? system : directory + "/" + system;
    try {
      s.system = loadSystemConfig(path);
    } catch (const ConfigError& e) {
      r.fail("system", std::string("cannot use the system config: ") + e.what());
    }
  } else {
    s.system = defaultSystemConfig();
  }
  SystemConfig& c = s.system;
  if (r.has("object")) {
    TomlReader o = r.table("object");
    const auto p = o.numbers<3>("position_m", {-5.0, 5.0});
    c.sim.baseToObject.p = Vec3(p[0], p[1], p[2]);
    c.sim.baseToObject.R = rpy(o.numbers<3>("rpy_rad", {-10.0, 10.0}));
    o.finish();
  }
  if (r.has("gripper_arm")) {
    TomlReader g = r.table("gripper_arm");
    c.sim.gripperQ0 = joints(g.numbers<6>("q0_rad", {-10.0, 10.0}));
    g.finish();
  }
  if (r.has("camera_arm")) {
    TomlReader k = r.table("camera_arm");
    if (k.has("base_position_m")) {
      const auto p = k.numbers<3>("base_position_m", {-5.0, 5.0});
      c.controller.cameraArmBase.p = Vec3(p[0], p[1], p[2]);
    }
    if (k.has("base_rpy_rad")) c.controller.cameraArmBase.R = rpy(k.numbers<3>("base_rpy_rad", {-10.0, 10.0}));
    if (k.has("q0_rad")) c.sim.cameraQ0 = joints(k.numbers<6>("q0_rad", {-10.0, 10.0}));
    c.controller.costs.collision.base_T_camera_base = c.controller.cameraArmBase;
    k.finish();
  }
  if (r.has("trajectory")) {
    TomlReader t = r.table("trajectory");
    TrajectoryParameters& p = c.controller.trajectory;
    if (t.has("control_points")) {
      p.controlPointCount = static_cast<int>(t.integer("control_points", kMinControlPoints, kMaxControlPoints));
      p.operatorGains = TrajectoryParameters::linearGains(p.controlPointCount);
    }
    p.approachDistance = t.numberOr("approach_distance_m", p.approachDistance, {0.01, 2.0});
    t.finish();
  }
  for (TomlReader& h : r.tables("hand")) {
    HandWindow w;
    w.from = h.number("from_s", {0.0, 86400.0});
    w.to = h.number("to_s", {0.0, 86400.0});
    if (w.to < w.from) h.fail("to_s", "must not be before from_s");
    const auto l = h.numbers<3>("lambda", {-1.0, 1.0});
    w.lambda = Vec3(l[0], l[1], l[2]);
    w.lambdaU = h.numberOr("lambda_u", 0.0, {-1.0, 1.0});
    h.finish();
    s.hand.push_back(w);
  }
  for (TomlReader& f : r.tables("fault")) {
    FaultWindow w;
    w.at = f.number("at_s", {0.0, 86400.0});
    w.duration = f.number("duration_s", {0.0, 86400.0});
    const std::string kind =
        f.choice("kind", {"vision_dropout", "haptic_link_loss", "haptic_delay", "drive_fault", "loop_stall",
                          "heartbeat_loss", "datagram_loss", "estop", "vision_future_timestamp"});
    w.name = kind;
    w.kind = kind == "vision_dropout"            ? FaultKind::kVisionDropout
             : kind == "haptic_link_loss"        ? FaultKind::kHapticLinkLoss
             : kind == "haptic_delay"            ? FaultKind::kHapticDelay
             : kind == "loop_stall"              ? FaultKind::kLoopStall
             : kind == "heartbeat_loss"          ? FaultKind::kHeartbeatLoss
             : kind == "datagram_loss"           ? FaultKind::kDatagramLoss
             : kind == "estop"                   ? FaultKind::kEstop
             : kind == "vision_future_timestamp" ? FaultKind::kVisionFutureTimestamp
                                                 : FaultKind::kDriveFault;
    if (w.kind == FaultKind::kHapticDelay) {
      w.delay = f.number("delay_ms", {0.0, 250.0}) * 1e-3;
    } else if (f.has("delay_ms")) {
      f.fail("delay_ms", "only for kind = \"haptic_delay\"");
    }
    if (w.kind == FaultKind::kDatagramLoss) {
      w.loss = f.number("loss", {0.0, 1.0});
    } else if (f.has("loss")) {
      f.fail("loss", "only for kind = \"datagram_loss\"");
    }
    if (w.kind == FaultKind::kVisionFutureTimestamp) {
      w.offset = f.number("offset_ms", {0.0, 10000.0}) * 1e-3;
    } else if (f.has("offset_ms")) {
      f.fail("offset_ms", "only for kind = \"vision_future_timestamp\"");
    }
    f.finish();
    s.faults.push_back(w);
  }
}

}  // namespace

Scenario parseScenario(std::string_view text, const std::string& file, const std::string& directory) {
  TomlReader reader = TomlReader::parse(text, file);
  Scenario s;
  s.file = file;
  s.text = std::string(text);
  readScenario(reader, directory, s);
  reader.finish();
  return s;
}

Scenario loadScenario(const std::string& path) {
  return parseScenario(readConfigText(path), path, directoryOf(path));
}

bool benchOnly(FaultKind kind) noexcept {
  return kind == FaultKind::kHeartbeatLoss || kind == FaultKind::kDatagramLoss || kind == FaultKind::kEstop ||
         kind == FaultKind::kVisionFutureTimestamp;
}

sim::SimFaults faultsAt(const std::vector<FaultWindow>& faults, double t) noexcept {
  sim::SimFaults f;
  for (const FaultWindow& w : faults) {
    if (t < w.at || t >= w.at + w.duration) continue;
    switch (w.kind) {
      case FaultKind::kVisionDropout: f.visionDropout = true; break;
      case FaultKind::kHapticLinkLoss: f.hapticLinkLoss = true; break;
      case FaultKind::kHapticDelay: f.hapticDelay = w.delay; break;
      case FaultKind::kDriveFault: f.driveFault = true; break;
      case FaultKind::kLoopStall: break;  // not a device condition: stallStartingAt
      case FaultKind::kHeartbeatLoss:
      case FaultKind::kDatagramLoss:
      case FaultKind::kEstop:
      case FaultKind::kVisionFutureTimestamp: break;  // the bench's (isc-sim refuses them)
    }
  }
  return f;
}

double stallStartingAt(const std::vector<FaultWindow>& faults, double t, double period) noexcept {
  for (const FaultWindow& w : faults) {
    if (w.kind == FaultKind::kLoopStall && w.at <= t && t < w.at + period) return w.duration;
  }
  return 0.0;
}

}  // namespace isc
