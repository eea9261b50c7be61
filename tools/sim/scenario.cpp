#include "tools/sim/scenario.hpp"

#include <algorithm>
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
  if (r.has("vision")) {
    TomlReader v = r.table("vision");
    if (v.has("source")) s.vision = v.choice("source", {"ideal", "visp"}) == "visp" ? VisionSource::kVisp : VisionSource::kIdeal;
    // The tracker's configuration, relative to the scenario's folder (config/scenarios/ ->
    // config/vision/tracker.toml by default).
    const std::string tracker = v.has("tracker_config") ? v.string("tracker_config") : "../vision/tracker.toml";
    if (v.has("tracker_config") && s.vision != VisionSource::kVisp) v.fail("tracker_config", "only for source = \"visp\"");
    s.trackerConfig = !tracker.empty() && tracker[0] == '/' ? tracker : directory + "/" + tracker;
    // The camera's timing, for either source; the noise is the ideal tracker's (ViSP's error
    // is what it measures on the rendered images).
    SimConfig& sim = c.sim;
    sim.visionRate = v.numberOr("rate_hz", sim.visionRate, {1.0, 1000.0});
    sim.visionLatency = v.numberOr("latency_ms", sim.visionLatency * 1e3, {0.0, 1000.0}) * 1e-3;
    if (sim.visionLatency * sim.visionRate > SimConfig::kMaxVisionFramesInFlight) {
      v.fail(v.has("latency_ms") ? "latency_ms" : "rate_hz",
             "latency x rate keeps more than " + std::to_string(SimConfig::kMaxVisionFramesInFlight) + " frames in flight");
    }
    for (const char* key : {"position_noise_m", "angle_noise_rad"}) {
      if (v.has(key) && s.vision == VisionSource::kVisp) v.fail(key, "only for source = \"ideal\"");
    }
    sim.visionPositionNoise = v.numberOr("position_noise_m", sim.visionPositionNoise, {0.0, 0.1});
    sim.visionAngleNoise = v.numberOr("angle_noise_rad", sim.visionAngleNoise, {0.0, 0.5});
    v.finish();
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
        f.choice("kind", {"vision_dropout", "haptic_link_loss", "haptic_delay", "haptic_loss", "drive_fault",
                          "loop_stall", "heartbeat_loss", "datagram_loss", "estop", "vision_future_timestamp"});
    w.name = kind;
    w.kind = kind == "vision_dropout"            ? FaultKind::kVisionDropout
             : kind == "haptic_link_loss"        ? FaultKind::kHapticLinkLoss
             : kind == "haptic_delay"            ? FaultKind::kHapticDelay
             : kind == "haptic_loss"             ? FaultKind::kHapticLoss
             : kind == "loop_stall"              ? FaultKind::kLoopStall
             : kind == "heartbeat_loss"          ? FaultKind::kHeartbeatLoss
             : kind == "datagram_loss"           ? FaultKind::kDatagramLoss
             : kind == "estop"                   ? FaultKind::kEstop
             : kind == "vision_future_timestamp" ? FaultKind::kVisionFutureTimestamp
                                                 : FaultKind::kDriveFault;
    const bool delayKind = w.kind == FaultKind::kHapticDelay;
    const bool linkKind = delayKind || w.kind == FaultKind::kHapticLoss;
    // Every key belongs to some kinds; on another kind it is an error naming it.
    auto only = [&](const char* key, bool allowed, const char* kinds) {
      if (!allowed && f.has(key)) f.fail(key, std::string("only for kind = ") + kinds);
      return allowed;
    };
    const Range delayRange{0.0, kMaxScenarioDelayMs};
    if (only("delay_ms", delayKind, "\"haptic_delay\"")) {
      const bool apart = f.has("delay_up_ms") || f.has("delay_down_ms");
      const double both = apart ? f.numberOr("delay_ms", 0.0, delayRange) : f.number("delay_ms", delayRange);
      w.delayUp = f.numberOr("delay_up_ms", both, delayRange) * 1e-3;
      w.delayDown = f.numberOr("delay_down_ms", both, delayRange) * 1e-3;
    }
    only("delay_up_ms", delayKind, "\"haptic_delay\"");
    only("delay_down_ms", delayKind, "\"haptic_delay\"");
    if (only("loss", w.kind == FaultKind::kHapticLoss || w.kind == FaultKind::kDatagramLoss,
             "\"haptic_loss\" or \"datagram_loss\"")) {
      w.loss = f.number("loss", {0.0, 1.0});
    }
    if (only("jitter_ms", linkKind, "\"haptic_delay\" or \"haptic_loss\"")) {
      w.jitter = f.numberOr("jitter_ms", 0.0, {0.0, kMaxScenarioJitterMs}) * 1e-3;
    }
    if (only("seed", linkKind, "\"haptic_delay\" or \"haptic_loss\"")) {
      w.seed = static_cast<std::uint64_t>(f.integerOr("seed", 1, 1, 1000000000));
    }
    // The cell's link holds kHapticLinkRing periods in flight: a shorter period holds less time.
    const double inFlight = static_cast<double>(sim::kHapticLinkRing - 1) * c.controller.period;
    if (std::max(w.delayUp, w.delayDown) + w.jitter >= inFlight) {
      const bool upLonger = w.delayUp >= w.delayDown;
      const char* key = upLonger && f.has("delay_up_ms")    ? "delay_up_ms"
                        : !upLonger && f.has("delay_down_ms") ? "delay_down_ms"
                        : f.has("delay_ms")                  ? "delay_ms"
                                                             : "jitter_ms";
      f.fail(key,
             "delay + jitter must stay below " + std::to_string(inFlight * 1e3) + " ms at period_s = " +
                 std::to_string(c.controller.period) + " (the simulated link's capacity)");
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
      case FaultKind::kHapticDelay:
        f.hapticDelayUp = std::max(f.hapticDelayUp, w.delayUp);
        f.hapticDelayDown = std::max(f.hapticDelayDown, w.delayDown);
        f.hapticJitter = std::max(f.hapticJitter, w.jitter);
        f.hapticLinkSeed = w.seed;
        break;
      case FaultKind::kHapticLoss:
        f.hapticLoss = std::max(f.hapticLoss, w.loss);
        f.hapticJitter = std::max(f.hapticJitter, w.jitter);
        f.hapticLinkSeed = w.seed;
        break;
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
