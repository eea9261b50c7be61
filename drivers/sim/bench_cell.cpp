#include "drivers/sim/bench_cell.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "drivers/can/socketcan_transport.hpp"
#include "drivers/vision_shm/isc_scene_truth.h"
#include "drivers/vision_shm/isc_vision_writer.h"

namespace isc::sim {
namespace {

using drivers::cia402::State;

const char* stateName(State s) noexcept {
  switch (s) {
    case State::kNotReadyToSwitchOn: return "not_ready_to_switch_on";
    case State::kSwitchOnDisabled: return "switch_on_disabled";
    case State::kReadyToSwitchOn: return "ready_to_switch_on";
    case State::kSwitchedOn: return "switched_on";
    case State::kOperationEnabled: return "operation_enabled";
    case State::kQuickStopActive: return "quick_stop_active";
    case State::kFaultReactionActive: return "fault_reaction_active";
    case State::kFault: return "fault";
  }
  return "unknown";
}

/// The joint UDP bridge's four states in CiA 402's words, so both buses read alike.
const char* statusName(hal::DriveStatus s) noexcept {
  switch (s) {
    case hal::DriveStatus::kDisabled: return "switch_on_disabled";
    case hal::DriveStatus::kEnabled: return "operation_enabled";
    case hal::DriveStatus::kQuickStop: return "quick_stop_active";
    case hal::DriveStatus::kFault: return "fault";
    case hal::DriveStatus::kLinkLost: return "link_lost";
  }
  return "unknown";
}

std::FILE* create(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error(path + ": cannot create: " + std::strerror(errno));
  return f;
}

void toArray(const Pose& pose, isc_vision_pose& out) {
  const Quat q(pose.R);
  for (int i = 0; i < 3; ++i) out.p[i] = pose.p[i];
  out.q[0] = q.w();
  out.q[1] = q.x();
  out.q[2] = q.y();
  out.q[3] = q.z();
}

int quality(hal::PoseQuality q) {
  switch (q) {
    case hal::PoseQuality::kOk: return ISC_VISION_OK;
    case hal::PoseQuality::kDegraded: return ISC_VISION_DEGRADED;
    case hal::PoseQuality::kLost: return ISC_VISION_LOST;
  }
  return ISC_VISION_LOST;
}

}  // namespace

const char* toString(BenchFaultKind kind) noexcept {
  switch (kind) {
    case BenchFaultKind::kHapticLinkLoss: return "haptic_link_loss";
    case BenchFaultKind::kDriveFault: return "drive_fault";
    case BenchFaultKind::kVisionDropout: return "vision_dropout";
    case BenchFaultKind::kHeartbeatLoss: return "heartbeat_loss";
    case BenchFaultKind::kEstop: return "estop";
    case BenchFaultKind::kVisionFutureTimestamp: return "vision_future_timestamp";
    case BenchFaultKind::kDatagramLoss: return "datagram_loss";
    case BenchFaultKind::kHapticDelay: return "haptic_delay";
    case BenchFaultKind::kHapticLoss: return "haptic_loss";
  }
  return "unknown";
}

/// The gateway's end of one CiA 402 bus: the nodes, and what they send going onto the wire.
struct BenchCell::CanSide final : CanFrameSink {
  explicit CanSide(std::unique_ptr<drivers::CanTransport> t) : owned(std::move(t)), transport(*owned) {}
  void deliver(const drivers::CanFrame& frame) noexcept override {
    if (dropHeartbeats && frame.id >= drivers::cia402::kHeartbeatBase &&
        frame.id <= drivers::cia402::kHeartbeatBase + 127) {
      ++dropped;
      return;
    }
    if (loss > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(*rng) < loss) {
      ++dropped;
      if (udp != nullptr) udp->skipSequence();  // lost on the wire: the host sees the gap
      return;
    }
    if (transport.send(frame) != drivers::CanIo::kOk) ++sendFailures;
    ++sent;
  }
  std::unique_ptr<drivers::CanTransport> owned;
  drivers::CanTransport& transport;
  drivers::UdpCanTransport* udp = nullptr;  ///< `transport` when CAN goes over UDP
  std::uint64_t sent = 0;
  std::uint64_t received = 0;
  std::vector<Cia402SimNode> nodes;
  std::mt19937_64* rng = nullptr;
  double loss = 0.0;
  bool dropHeartbeats = false;
  std::uint64_t dropped = 0;
  std::uint64_t sendFailures = 0;
  std::array<int, hal::kJointsPerArm> lastNmt{};
};

namespace {

/// The gateway renders the coupling (VirtuoseDeviceSimulator), so the cell's own device end
/// applies what the gateway hands it: its forces, never a second coupling.
SimCellParameters forcesFromTheGateway(SimCellParameters p) {
  p.couplingAtDevice = false;
  return p;
}

std::uint64_t wireSeed(const BenchCellConfig& c) {
  for (const BenchFault& f : c.faults) {
    if (f.kind == BenchFaultKind::kHapticDelay || f.kind == BenchFaultKind::kHapticLoss) return f.seed;
  }
  return c.seed;
}

}  // namespace

BenchCell::BenchCell(const BenchCellConfig& config, const hal::Clock& clock, double start)
    : config_(config),
      clock_(clock),
      start_(start),
      hand_(config.hand, config.travel),
      cell_(forcesFromTheGateway(config.cell), hand_),
      haptic_(config.haptic, clock, config.cell.period, wireSeed(config)),
      rng_(config.seed),
      faultActive_(config.faults.size(), false) {
  openArm(gripper_, config.gripperArm, SimCell::Arm::kGripper, "gripper_arm");
  openArm(camera_, config.cameraArm, SimCell::Arm::kCamera, "camera_arm");
  char err[256] = {};
  const char* group = config.visionGroup.empty() ? nullptr : config.visionGroup.c_str();
  if (!config.sceneTruthShm.empty()) {
    sceneTruth_ = isc_scene_truth_writer_open(config.sceneTruthShm.c_str(), 0640, group, err, sizeof err);
    if (sceneTruth_ == nullptr) throw std::runtime_error("scene truth segment " + config.sceneTruthShm + ": " + err);
  } else {
    vision_ = isc_vision_writer_open_group(config.visionShm.c_str(), 0640, group, err, sizeof err);
    if (vision_ == nullptr) throw std::runtime_error("vision segment " + config.visionShm + ": " + err);
  }
  if (!config.outDir.empty()) {
    ::mkdir(config.outDir.c_str(), 0755);  // an existing directory is fine; a failure shows at create()
    events_file_ = create(config.outDir + "/cell_events.jsonl");
    csv_ = create(config.outDir + "/cell.csv");
    std::fprintf(csv_, "t");
    for (const char* arm : {"gripper", "camera"}) {
      for (int j = 1; j <= 6; ++j) std::fprintf(csv_, ",%s_q%d", arm, j);
    }
    for (int i = 1; i <= 4; ++i) std::fprintf(csv_, ",device_y%d", i);
    for (int i = 1; i <= 4; ++i) std::fprintf(csv_, ",device_force%d", i);
    std::fprintf(csv_, ",deadman,estop,haptic_link_up");
    for (const char* arm : {"gripper", "camera"}) {
      for (int j = 1; j <= 6; ++j) std::fprintf(csv_, ",%s_state%d", arm, j);
    }
    std::fprintf(csv_, "\n");
    // isc-sim's device.csv columns (docs/simulation.md), every period: the same checker reads both.
    device_ = create(config.outDir + "/device.csv");
    std::fprintf(device_, "t,y_1,y_2,y_3,y_4,tau_1,tau_2,tau_3,tau_4,psibar_1,psibar_2,psibar_3,psibar_4,tank,W,"
                          "command_fresh\n");
  }
}

BenchCell::~BenchCell() {
  flush();
  if (events_file_ != nullptr) std::fclose(events_file_);
  if (csv_ != nullptr) std::fclose(csv_);
  if (device_ != nullptr) std::fclose(device_);
  if (vision_ != nullptr) isc_vision_writer_close(vision_, 1);
  if (sceneTruth_ != nullptr) isc_scene_truth_writer_close(sceneTruth_, 1);
}

void BenchCell::openArm(ArmEnd& end, const BenchArmConfig& c, SimCell::Arm arm, const std::string& name) {
  end.config = c;
  end.arm = arm;
  end.name = name;
  end.lastState.fill(-1);
  if (c.bus == BenchArmConfig::Bus::kJointUdp) {
    end.bridge = std::make_unique<JointUdpDriveSimulator>(c.jointUdp, clock_, cell_.drives(arm));
    return;
  }
  if (c.socketCan) {
    // The nodes' side of a (v)CAN bus: every frame, no filter (the firmware's own socket
    // does not see its frames looped back; ours sees them).
    end.can = std::make_unique<CanSide>(std::make_unique<drivers::SocketCanTransport>(c.canInterface));
  } else {
    auto udp = std::make_unique<drivers::UdpCanTransport>(c.canUdp, clock_);
    drivers::UdpCanTransport* wire = udp.get();
    end.can = std::make_unique<CanSide>(std::move(udp));
    end.can->udp = wire;
  }
  end.can->rng = &rng_;
  end.can->lastNmt.fill(-1);
  const JointVector q0 = cell_.joints(arm);
  for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
    const drivers::JointScaling& s = c.scaling[j];
    Cia402SimNodeParams p;
    p.nodeId = c.nodeIds[j];
    p.timeConstant = config_.cell.jointTimeConstant;
    p.maxVelocity = 2.0 * s.countsPerRad;  // SimCell's drives: 2 rad/s
    p.heartbeatPeriod = c.heartbeatPeriod;
    p.initialPosition = static_cast<std::int32_t>(
        std::lround(static_cast<double>(s.offset) + s.direction * q0[static_cast<Eigen::Index>(j)] * s.countsPerRad));
    end.can->nodes.emplace_back(p);
  }
  cell_.setExternalJoints(arm, canJoints(end));
}

JointVector BenchCell::canJoints(const ArmEnd& end) const noexcept {
  JointVector q = JointVector::Zero();
  for (std::size_t j = 0; j < end.can->nodes.size(); ++j) {
    const drivers::JointScaling& s = end.config.scaling[j];
    q[static_cast<Eigen::Index>(j)] =
        s.direction * (static_cast<double>(end.can->nodes[j].position()) - static_cast<double>(s.offset)) / s.countsPerRad;
  }
  return q;
}

bool BenchCell::active(BenchFaultKind kind, double t) const noexcept {
  for (const BenchFault& f : config_.faults) {
    if (f.kind == kind && t >= f.at && t < f.at + f.duration) return true;
  }
  return false;
}

double BenchCell::lossFraction(double t) const noexcept {
  double loss = 0.0;
  for (const BenchFault& f : config_.faults) {
    if (f.kind == BenchFaultKind::kDatagramLoss && t >= f.at && t < f.at + f.duration) loss = std::max(loss, f.loss);
  }
  return loss;
}

void BenchCell::wireCondition(double t, WireCondition& down, WireCondition& up) const noexcept {
  down = WireCondition{};
  for (const BenchFault& f : config_.faults) {
    if (!(t >= f.at && t < f.at + f.duration)) continue;
    if (f.kind == BenchFaultKind::kHapticDelay) {
      down.delay = std::max(down.delay, f.delayDown);
      up.delay = std::max(up.delay, f.delayUp);
    } else if (f.kind == BenchFaultKind::kHapticLoss) {
      down.loss = std::max(down.loss, f.loss);
    } else {
      continue;
    }
    down.jitter = std::max(down.jitter, f.jitter);
  }
  up.jitter = down.jitter;
  up.loss = down.loss;
}

void BenchCell::event(double t, const std::string& device, const std::string& what) {
  if (events_file_ == nullptr) return;
  const nlohmann::json line = {{"t", std::round(t * 1e6) / 1e6}, {"device", device}, {"event", what}};
  if (std::fprintf(events_file_, "%s\n", line.dump().c_str()) < 0 && error_.empty()) {
    error_ = config_.outDir + "/cell_events.jsonl: write failed: " + std::strerror(errno);
  }
  ++events_;
}

bool BenchCell::tick(double t, int steps) {
  const double dt = config_.cell.period;
  // Faults starting or ending now are events of their own.
  for (std::size_t i = 0; i < config_.faults.size(); ++i) {
    const BenchFault& f = config_.faults[i];
    const bool on = t >= f.at && t < f.at + f.duration;
    if (on != faultActive_[i]) {
      event(t, std::string("fault.") + toString(f.kind), on ? "injected" : "cleared");
      faultActive_[i] = on;
    }
  }
  const bool linkLoss = active(BenchFaultKind::kHapticLinkLoss, t);
  const bool estop = active(BenchFaultKind::kEstop, t);
  const double loss = lossFraction(t);
  auto lost = [&] { return loss > 0.0 && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < loss; };

  // 1. Every wire in: the haptic command (through the wire's delay and loss), the drives'
  // frames and datagrams.
  WireCondition down;
  WireCondition up;
  wireCondition(t, down, up);
  haptic_.setWire(down, up);
  if (!linkLoss) (void)haptic_.poll();
  maxRoundTrip_ = std::max(maxRoundTrip_, haptic_.roundTrip());
  for (ArmEnd* end : {&gripper_, &camera_}) {
    if (end->bridge) {
      end->bridge->receiveCommands();
    } else {
      for (int i = 0; i < 256; ++i) {  // bounded: a flood is read over several wake-ups
        drivers::CanFrame f;
        const drivers::CanIo r = end->can->transport.receive(f);
        if (r == drivers::CanIo::kWouldBlock || r == drivers::CanIo::kError) break;
        if (r != drivers::CanIo::kOk) continue;
        ++end->can->received;
        for (Cia402SimNode& n : end->can->nodes) n.onFrame(f, *end->can);
        // After every frame, stamped when it was read (not at the wake-up's start, which can be
        // before the frame was sent): a quick stop and the disable behind it can come in one
        // wake-up of a late isc-cell, and the state between them must still reach cell_events.jsonl.
        recordNodeStates(*end, std::max(t, clock_.now() - start_));
      }
    }
  }
  if (active(BenchFaultKind::kDriveFault, t)) {
    if (gripper_.can) {
      if (gripper_.can->nodes[0].state() != State::kFault) gripper_.can->nodes[0].injectFault(0x2310, *gripper_.can);
    } else if (cell_.drives(SimCell::Arm::kGripper).status(0) != hal::DriveStatus::kFault) {
      cell_.drives(SimCell::Arm::kGripper).injectFault(0);
    }
  }

  // 2. The world, `steps` periods.
  SimFaults world;
  world.visionDropout = active(BenchFaultKind::kVisionDropout, t);
  for (int k = 0; k < steps; ++k) {
    for (ArmEnd* end : {&gripper_, &camera_}) {
      if (!end->can) continue;
      end->can->loss = loss;
      end->can->dropHeartbeats = active(BenchFaultKind::kHeartbeatLoss, t);
      for (Cia402SimNode& n : end->can->nodes) n.advance(dt, *end->can);
      recordNodeStates(*end, t - (steps - 1 - k) * dt);
      cell_.setExternalJoints(end->arm, canJoints(*end));
    }
    // The device's own period: the gateway renders on the handle's sample now (the coupling
    // at the device, or the firmware's force), and the cell applies it over the period. Cut
    // off from the firmware (haptic_link_loss) it applies nothing.
    const MasterVector y = cell_.devicePosition();
    const bool deadman = hand_.deadman(cell_.time());
    const hal::HapticVector& tau = haptic_.render(y, deadman && !linkLoss);
    appliedForce_ = linkLoss ? hal::HapticVector::Zero() : tau;
    couplingSeen_ = couplingSeen_ || haptic_.sample().coupling;
    hal::HapticCommand command;
    command.force = appliedForce_;
    command.forcesEnabled = true;  // zero already unless the firmware enabled them
    (void)cell_.haptic().write(command);
    cell_.advance(world);
    writeRow(t - (steps - 1 - k) * dt);
    writeDeviceRow(t - (steps - 1 - k) * dt, y);
  }

  // 3. Every wire out: the drives' states, the device's state, the camera's poses.
  for (ArmEnd* end : {&gripper_, &camera_}) {
    if (end->bridge) {
      if (lost()) {
        end->bridge->loseState();
      } else {
        end->bridge->sendState();
      }
    }
  }
  const hal::HapticState& hs = cell_.haptic().state();
  if (!linkLoss && lost()) {
    haptic_.losePublish();
  } else if (!linkLoss) {
    hal::HapticButtons b = hs.buttons;
    b.estop = estop;
    (void)haptic_.publish(hs.position, hs.velocity, b, false);
  }
  const hal::VisionReading v = cell_.vision().latest();
  if (v.status == hal::VisionReadStatus::kNewSample && !world.visionDropout) {
    isc_vision_pose cMo{};
    isc_vision_pose cMg{};
    toArray(v.sample.cTo, cMo);
    toArray(v.sample.cTg, cMg);
    // Cell time runs with the wake-ups; periods dropped after a long stop of isc-cell show
    // as t ahead of it, and the capture time stays on the clock the firmware reads.
    double capture = start_ + v.sample.captureTime + std::max(0.0, t - cell_.time());
    for (const BenchFault& f : config_.faults) {
      if (f.kind == BenchFaultKind::kVisionFutureTimestamp && t >= f.at && t < f.at + f.duration) capture += f.offset;
    }
    if (sceneTruth_ != nullptr) {
      // What the camera sees, when: a vision process of its own tracks and publishes it.
      unsigned present = 0;
      if (v.sample.cToQuality != hal::PoseQuality::kLost) present |= ISC_SCENE_OBJECT;
      if (v.sample.cTgQuality != hal::PoseQuality::kLost) present |= ISC_SCENE_GRIPPER;
      if (isc_scene_truth_publish(sceneTruth_, &cMo, &cMg, present, capture) != 0) {
        event(t, "camera", "publish_refused");
      }
    } else if (isc_vision_writer_publish(vision_, &cMo, quality(v.sample.cToQuality), &cMg,
                                         quality(v.sample.cTgQuality), capture) != 0) {
      event(t, "camera", "publish_refused");
    }
  }

  // 4. What changed, as events, stamped when seen: a wake-up stopped after reading its t
  // (SIGSTOP, a CPU-quota pause) resumes with t from before the stop, and what its wires
  // brought in after the resumption must not be dated before it.
  const double seen = std::max(t, clock_.now() - start_);
  const bool linkUp = haptic_.commandLinkUp() && !linkLoss;
  if (linkUp != lastHapticLink_) event(seen, "haptic", linkUp ? "link_up" : "link_down");
  if (hs.buttons.deadman != lastDeadman_) event(seen, "haptic", hs.buttons.deadman ? "deadman_pressed" : "deadman_released");
  if (estop != lastEstop_) event(seen, "haptic", estop ? "estop_pressed" : "estop_released");
  const bool forces = appliedForce_.squaredNorm() > 0.0;
  if (forces != lastForces_) event(seen, "haptic", forces ? "force_applied" : "force_zero");
  lastHapticLink_ = linkUp;
  lastDeadman_ = hs.buttons.deadman;
  lastEstop_ = estop;
  lastForces_ = forces;
  recordArm(gripper_, seen);
  recordArm(camera_, seen);
  lastT_ = t;
  return error_.empty();
}

void BenchCell::recordArm(ArmEnd& end, double t) {
  bool linkUp = false;
  if (end.bridge) {
    linkUp = end.bridge->commandLinkUp();
    const hal::JointDriveState d = end.bridge->drives().read();
    for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
      const int s = static_cast<int>(d.status[j]);
      if (s != end.lastState[j]) {
        event(t, end.name + ".joint" + std::to_string(j + 1), statusName(d.status[j]));
        end.lastState[j] = s;
      }
    }
  } else {
    // The bus is up while the host's frames arrive: one within the last 50 ms.
    const std::uint64_t accepted = end.can->received;
    if (accepted != end.lastAccepted) {
      end.lastAccepted = accepted;
      end.lastAcceptedT = t;
    }
    linkUp = end.lastAcceptedT >= 0.0 && t - end.lastAcceptedT <= 0.05;
    recordNodeStates(end, t);
    for (std::size_t j = 0; j < end.can->nodes.size(); ++j) {
      const Cia402SimNode& n = end.can->nodes[j];
      const std::string device = end.name + ".joint" + std::to_string(j + 1);
      const int nmt = static_cast<int>(n.nmtState());
      if (nmt != end.can->lastNmt[j]) {
        event(t, device, nmt == drivers::cia402::kNmtOperational ? "nmt_operational"
                         : nmt == drivers::cia402::kNmtStopped   ? "nmt_stopped"
                                                                  : "nmt_pre_operational");
        end.can->lastNmt[j] = nmt;
      }
      if (n.heartbeatEvents() != end.lastHeartbeatEvents[j]) {
        event(t, device, "heartbeat_consumer_timeout");
        end.lastHeartbeatEvents[j] = n.heartbeatEvents();
      }
    }
  }
  if (linkUp != end.lastLinkUp) event(t, end.name, linkUp ? "link_up" : "link_down");
  end.lastLinkUp = linkUp;
}

void BenchCell::recordNodeStates(ArmEnd& end, double t) {
  for (std::size_t j = 0; j < end.can->nodes.size(); ++j) {
    const int s = static_cast<int>(end.can->nodes[j].state());
    if (s != end.lastState[j]) {
      event(t, end.name + ".joint" + std::to_string(j + 1), stateName(end.can->nodes[j].state()));
      end.lastState[j] = s;
    }
  }
}

void BenchCell::writeDeviceRow(double t, const MasterVector& y) {
  if (device_ == nullptr) return;
  const SimDeviceSample& d = cell_.deviceSample();
  const VirtuoseDeviceSimulator::Sample& g = haptic_.sample();
  char line[1024];
  int n = std::snprintf(line, sizeof line, "%.17g", t);
  auto put = [&](double v) {
    if (n > 0 && static_cast<std::size_t>(n) < sizeof line) {
      n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%.17g", v == 0.0 ? 0.0 : v);
    }
  };
  for (int i = 0; i < 4; ++i) put(y[i]);
  for (int i = 0; i < 4; ++i) put(d.tau[i]);
  for (int i = 0; i < 4; ++i) put(g.psiBar[i]);
  put(g.reservoir);
  put(d.work);
  if (n <= 0 || static_cast<std::size_t>(n) >= sizeof line - 3) return;
  line[n++] = ',';
  line[n++] = g.commandFresh ? '1' : '0';
  line[n++] = '\n';
  if (std::fwrite(line, 1, static_cast<std::size_t>(n), device_) != static_cast<std::size_t>(n) && error_.empty()) {
    error_ = config_.outDir + "/device.csv: write failed: " + std::strerror(errno);
  }
}

void BenchCell::writeRow(double t) {
  if (csv_ == nullptr) return;
  char line[1024];
  int n = std::snprintf(line, sizeof line, "%.4f", t);
  auto put = [&](int decimals, double v) {
    if (n > 0 && static_cast<std::size_t>(n) < sizeof line) {
      n += std::snprintf(line + n, sizeof line - static_cast<std::size_t>(n), ",%.*f", decimals, v);
    }
  };
  for (SimCell::Arm arm : {SimCell::Arm::kGripper, SimCell::Arm::kCamera}) {
    const JointVector q = cell_.joints(arm);
    for (int j = 0; j < 6; ++j) put(6, q[j]);
  }
  const hal::HapticState& hs = cell_.haptic().state();
  for (int i = 0; i < 4; ++i) put(6, hs.position[i]);
  for (int i = 0; i < 4; ++i) put(4, appliedForce_[i]);
  put(0, hs.buttons.deadman ? 1.0 : 0.0);
  put(0, lastEstop_ ? 1.0 : 0.0);
  put(0, lastHapticLink_ ? 1.0 : 0.0);
  for (const ArmEnd* end : {&gripper_, &camera_}) {
    for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) put(0, static_cast<double>(end->lastState[j]));
  }
  if (n <= 0 || static_cast<std::size_t>(n) >= sizeof line - 1) return;
  line[n++] = '\n';
  if (std::fwrite(line, 1, static_cast<std::size_t>(n), csv_) != static_cast<std::size_t>(n) && error_.empty()) {
    error_ = config_.outDir + "/cell.csv: write failed: " + std::strerror(errno);
  }
  ++rows_;
}

BenchCell::Truth BenchCell::truth() const noexcept {
  Truth t;
  t.gripper = cell_.gripperPose();
  t.object = cell_.objectPose();
  t.actuatorWork = cell_.actuatorWork();
  t.dissipated = cell_.dissipated();
  t.time = cell_.time();
  t.couplingAtDevice = couplingSeen_;
  t.commandsLostOnWire = haptic_.downLine().lost() + haptic_.downLine().overflowed();
  t.statesLostOnWire = haptic_.upLine().lost() + haptic_.upLine().overflowed();
  t.commandsRefused = haptic_.counters().badValue;
  t.maxRoundTrip = maxRoundTrip_;
  return t;
}

bool BenchCell::flush() {
  for (std::FILE* f : {events_file_, csv_, device_}) {
    if (f != nullptr && std::fflush(f) != 0 && error_.empty()) {
      error_ = config_.outDir + ": write failed: " + std::strerror(errno);
    }
  }
  return error_.empty();
}

}  // namespace isc::sim
