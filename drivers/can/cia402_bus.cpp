#include "drivers/can/cia402_bus.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace isc::drivers {

using cia402::State;
namespace cw = cia402::controlword;

Cia402Bus::Cia402Bus(const Cia402BusConfig& config, CanTransport& transport, const hal::Clock& clock)
    : config_(config), transport_(transport), clock_(clock) {
  for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
    const std::uint8_t id = config.nodeIds[j];
    if (id < 1 || id > 127) throw std::invalid_argument("Cia402Bus: node id " + std::to_string(id) + " not in 1..127");
    for (std::size_t k = 0; k < j; ++k) {
      if (config.nodeIds[k] == id)
        throw std::invalid_argument("Cia402Bus: node id " + std::to_string(id) + " used twice");
    }
    const JointScaling& s = config.scaling[j];
    if (!(s.countsPerRad > 0.0) || !std::isfinite(s.countsPerRad) || (s.direction != 1 && s.direction != -1)) {
      throw std::invalid_argument("Cia402Bus: joint " + std::to_string(j + 1) +
                                  ": countsPerRad must be > 0 and direction +1 or -1");
    }
  }
  if (config.consumerHeartbeatTime != 0.0) {
    const double ms = config.consumerHeartbeatTime * 1e3;
    if (!(ms >= 1.0 && ms <= 65535.0) || !(config.hostHeartbeatPeriod > 0.0) ||
        !(config.hostHeartbeatPeriod < config.consumerHeartbeatTime) || config.hostNodeId < 1 ||
        config.hostNodeId > 127) {
      throw std::invalid_argument("Cia402Bus: consumerHeartbeatTime must be 1 ms … 65.535 s and above "
                                  "hostHeartbeatPeriod (> 0), hostNodeId 1..127");
    }
    for (const std::uint8_t id : config.nodeIds) {
      if (id == config.hostNodeId) throw std::invalid_argument("Cia402Bus: hostNodeId is a drive's node id");
    }
  }
  if (!(config.heartbeatTimeout > 0.0) || !(config.cyclePeriod > 0.0) || config.maxFramesPerTick < 1) {
    throw std::invalid_argument("Cia402Bus: heartbeatTimeout and cyclePeriod must be > 0, maxFramesPerTick >= 1");
  }
}

double Cia402Bus::toRad(std::size_t j, std::int32_t counts) const noexcept {
  const JointScaling& s = config_.scaling[j];
  return s.direction * (static_cast<double>(counts) - static_cast<double>(s.offset)) / s.countsPerRad;
}

bool Cia402Bus::toCounts(std::size_t j, double q, std::int32_t& counts) const noexcept {
  const JointScaling& s = config_.scaling[j];
  const double c = std::round(static_cast<double>(s.offset) + s.direction * q * s.countsPerRad);
  if (!std::isfinite(c) || c < std::numeric_limits<std::int32_t>::min() ||
      c > std::numeric_limits<std::int32_t>::max()) {
    return false;
  }
  counts = static_cast<std::int32_t>(c);
  return true;
}

bool Cia402Bus::sendFrame(const CanFrame& frame) noexcept {
  const CanIo r = transport_.send(frame);
  if (r != CanIo::kOk) {
    ++counters_.sendErrors;
    if (r == CanIo::kBusOff && !busOff_) {
      busOff_ = true;
      ++counters_.busOffEvents;
    }
    return false;
  }
  ++counters_.framesSent;
  return true;
}

bool Cia402Bus::configureConsumer(std::size_t j) noexcept {
  if (config_.consumerHeartbeatTime == 0.0) return true;
  const auto ms = static_cast<std::uint32_t>(std::lround(config_.consumerHeartbeatTime * 1e3));
  return sendFrame(cia402::makeSdoDownload(config_.nodeIds[j], cia402::kConsumerHeartbeatIndex, 1,
                                           (static_cast<std::uint32_t>(config_.hostNodeId) << 16) | ms));
}

hal::DriveResult Cia402Bus::start() noexcept {
  bool ok = true;
  for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
    ok = configureConsumer(j) && ok;
    ok = sendFrame(cia402::makeNmt(cia402::kNmtStart, config_.nodeIds[j])) && ok;
    ++counters_.nmtStartsSent;
  }
  return ok ? hal::DriveResult::kOk : hal::DriveResult::kIoError;
}

int Cia402Bus::indexOf(std::uint32_t cobId, std::uint32_t base) const noexcept {
  if (cobId <= base || cobId > base + 127) return -1;
  for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
    if (cobId - base == config_.nodeIds[j]) return static_cast<int>(j);
  }
  return -1;
}

void Cia402Bus::handle(const CanFrame& f, double now) noexcept {
  if (f.extended) {
    ++counters_.unknownFrames;
    return;
  }
  if (const int j = indexOf(f.id, cia402::kTpdo1Base); j >= 0) {
    cia402::Tpdo1 pdo{};
    if (!cia402::decodeTpdo1(f, pdo)) {
      ++counters_.badLength;
      return;
    }
    Node& n = nodes_[static_cast<std::size_t>(j)];
    n.previousCounts = n.haveTpdo ? n.actualCounts : pdo.actualPosition;
    n.actualCounts = pdo.actualPosition;
    n.velocity =
        (toRad(static_cast<std::size_t>(j), n.actualCounts) - toRad(static_cast<std::size_t>(j), n.previousCounts)) /
        config_.cyclePeriod;
    n.state = cia402::decodeStatusword(pdo.statusword);
    n.haveTpdo = true;
    n.lastTpdo = now;
    ++counters_.tpdoReceived;
  } else if (const int h = indexOf(f.id, cia402::kHeartbeatBase); h >= 0) {
    if (f.dlc != 1) {
      ++counters_.badLength;
      return;
    }
    Node& n = nodes_[static_cast<std::size_t>(h)];
    n.heartbeatSeen = true;
    n.lastHeartbeat = now;
    n.operational = f.data[0] == cia402::kNmtOperational;
    ++counters_.heartbeatsReceived;
    if (!n.operational && f.data[0] != cia402::kNmtStopped) {
      // Booted or fell back to pre-operational: bring it back (bounded: once per heartbeat),
      // its watchdog configured again (a reboot resets it).
      configureConsumer(static_cast<std::size_t>(h));
      sendFrame(cia402::makeNmt(cia402::kNmtStart, config_.nodeIds[static_cast<std::size_t>(h)]));
      ++counters_.nmtStartsSent;
      n.haveTpdo = false;
    }
  } else if (const int e = indexOf(f.id, cia402::kEmcyBase); e >= 0) {
    cia402::Emcy emcy{};
    if (!cia402::decodeEmcy(f, emcy)) {
      ++counters_.badLength;
      return;
    }
    ++counters_.emcyReceived;
    if (emcy.errorCode != 0) {  // 0x0000 is "error reset or no error"
      Node& n = nodes_[static_cast<std::size_t>(e)];
      n.emcyFault = true;
      n.emcyCode = emcy.errorCode;
    }
  } else if (const int d = indexOf(f.id, cia402::kSdoTxBase); d >= 0) {
    std::uint16_t index = 0;
    std::uint8_t sub = 0;
    const int r = cia402::decodeSdoResponse(f, index, sub);
    if (r == 0 || index != cia402::kConsumerHeartbeatIndex || sub != 1) {
      ++counters_.unknownFrames;  // nothing else is asked of the drives
      return;
    }
    Node& n = nodes_[static_cast<std::size_t>(d)];
    n.consumerRefused = r < 0;
    ++(r > 0 ? counters_.sdoConfirmed : counters_.sdoAborted);
  } else {
    ++counters_.unknownFrames;
  }
}

hal::JointDriveState Cia402Bus::read() noexcept {
  const double now = clock_.now();
  for (int i = 0; i < config_.maxFramesPerTick; ++i) {
    CanFrame f;
    const CanIo r = transport_.receive(f);
    if (r == CanIo::kOk) {
      busOff_ = false;  // frames arrive again: the controller is back on the bus
      ++counters_.framesReceived;
      handle(f, now);
    } else if (r == CanIo::kIgnored) {
      ++counters_.ignoredFrames;  // a remote request or an error frame: read on, it hides no data frame
    } else if (r == CanIo::kBusOff) {
      if (!busOff_) ++counters_.busOffEvents;
      busOff_ = true;
      break;
    } else {
      if (r == CanIo::kError) ++counters_.receiveErrors;
      break;
    }
  }
  hal::JointDriveState s;
  s.timestamp = now;
  for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
    Node& n = nodes_[j];
    const bool up = !busOff_ && n.heartbeatSeen && n.operational && n.haveTpdo &&
                    (now - n.lastHeartbeat) <= config_.heartbeatTimeout &&
                    (now - n.lastTpdo) <= config_.heartbeatTimeout;
    if (n.linkUp && !up) ++counters_.heartbeatTimeouts;
    n.linkUp = up;
    if (n.haveTpdo) s.timestamp = std::min(s.timestamp, n.lastTpdo);
    const auto i = static_cast<Eigen::Index>(j);
    s.position[i] = toRad(j, n.actualCounts);
    s.velocity[i] = n.velocity;
    if (!up) {
      s.status[j] = hal::DriveStatus::kLinkLost;
    } else if (n.emcyFault || n.consumerRefused || n.state == State::kFault || n.state == State::kFaultReactionActive) {
      s.status[j] = hal::DriveStatus::kFault;
    } else if (n.state == State::kOperationEnabled) {
      s.status[j] = hal::DriveStatus::kEnabled;
    } else if (n.state == State::kQuickStopActive) {
      s.status[j] = hal::DriveStatus::kQuickStop;
    } else {
      s.status[j] = hal::DriveStatus::kDisabled;
    }
  }
  return s;
}

std::uint16_t Cia402Bus::controlwordFor(Node& n) noexcept {
  const bool inFault = n.state == State::kFault || n.state == State::kFaultReactionActive;
  if (n.faultResetPending) {
    if (inFault) return (n.lastControlword & cw::kFaultReset) != 0 ? cw::kDisableVoltage : cw::kFaultReset;
    n.faultResetPending = false;
    n.emcyFault = false;
    n.emcyCode = 0;
  }
  if (inFault || n.emcyFault) return cw::kDisableVoltage;
  switch (mode_) {
    case Mode::kEnable:
      switch (n.state) {
        case State::kSwitchOnDisabled: return cw::kShutdown;
        case State::kReadyToSwitchOn: return cw::kSwitchOn;
        case State::kSwitchedOn:
        case State::kOperationEnabled: return cw::kEnableOperation;
        default: return cw::kDisableVoltage;  // quick stop active, not ready: pass through switch-on disabled
      }
    case Mode::kQuickStop: return cw::kQuickStop;
    // Disable is power off (switch-on disabled), from any state: a category 1 stop ends there.
    case Mode::kDisable: return cw::kDisableVoltage;
  }
  return cw::kDisableVoltage;
}

hal::DriveResult Cia402Bus::writePositionTargets(const JointVector& target) noexcept {
  std::array<std::int32_t, hal::kJointsPerArm> counts{};
  for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
    if (!toCounts(j, target[static_cast<Eigen::Index>(j)], counts[j])) return hal::DriveResult::kRejected;
  }
  bool ok = true;
  for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
    Node& n = nodes_[j];
    const std::uint16_t c = controlwordFor(n);
    // Until the drive follows, command where it is, so enabling never jumps.
    const std::int32_t t = n.state == State::kOperationEnabled ? counts[j] : n.actualCounts;
    ok = sendFrame(cia402::makeRpdo1(config_.nodeIds[j], {c, t})) && ok;
    n.lastControlword = c;
  }
  ok = sendFrame(cia402::makeSync()) && ok;
  if (config_.consumerHeartbeatTime != 0.0) {
    // The host's heartbeat, which the drives' consumers watch: a host that stops, stops them.
    const double now = clock_.now();
    if (now - lastHostHeartbeat_ >= config_.hostHeartbeatPeriod) {
      ok = sendFrame(cia402::makeHeartbeat(config_.hostNodeId, cia402::kNmtOperational)) && ok;
      ++counters_.hostHeartbeatsSent;
      lastHostHeartbeat_ = now;
    }
  }
  return ok ? hal::DriveResult::kOk : hal::DriveResult::kIoError;
}

hal::DriveResult Cia402Bus::enable() noexcept {
  mode_ = Mode::kEnable;
  return hal::DriveResult::kOk;
}

hal::DriveResult Cia402Bus::disable() noexcept {
  mode_ = Mode::kDisable;
  return hal::DriveResult::kOk;
}

hal::DriveResult Cia402Bus::quickStop() noexcept {
  mode_ = Mode::kQuickStop;
  return hal::DriveResult::kOk;
}

hal::DriveResult Cia402Bus::faultReset() noexcept {
  mode_ = Mode::kDisable;
  for (Node& n : nodes_) {
    if (n.emcyFault || n.state == State::kFault || n.state == State::kFaultReactionActive) n.faultResetPending = true;
  }
  return hal::DriveResult::kOk;
}

}  // namespace isc::drivers
