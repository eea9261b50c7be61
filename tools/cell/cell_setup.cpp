#include "tools/cell/cell_setup.hpp"

#include "drivers/common/datagram_link.hpp"
#include "firmware/config/config_error.hpp"
#include "firmware/sim_setup.hpp"

namespace isc {
namespace {

/// The far end of one UDP peer: bind where the firmware sends, send where it listens.
drivers::UdpLinkConfig farEnd(const UdpEndpointConfig& e) {
  drivers::UdpLinkConfig c;
  c.localAddress = e.peerAddress;
  c.localPort = static_cast<std::uint16_t>(e.peerPort);
  c.peerAddress = e.localAddress;
  c.peerPort = static_cast<std::uint16_t>(e.localPort);
  c.linkTimeout = e.linkTimeout;
  if (!e.authKeyFile.empty()) c.key = drivers::loadLinkKey(e.authKeyFile);
  return c;
}

sim::BenchArmConfig arm(const ArmBusConfig& b) {
  sim::BenchArmConfig a;
  if (b.transport == "udp") {
    a.bus = sim::BenchArmConfig::Bus::kJointUdp;
    a.jointUdp = farEnd(b.udp);
    return a;
  }
  a.bus = sim::BenchArmConfig::Bus::kCia402;
  for (std::size_t i = 0; i < 6; ++i) {
    a.nodeIds[i] = static_cast<std::uint8_t>(b.nodeIds[i]);
    a.scaling[i].countsPerRad = b.countsPerRad[i];
    a.scaling[i].offset = static_cast<std::int32_t>(b.offsetCounts[i]);
    a.scaling[i].direction = b.directions[i];
  }
  a.socketCan = b.canTransport == "socketcan";
  a.canInterface = b.interface;
  a.canUdp.localAddress = b.canUdp.peerAddress;
  a.canUdp.localPort = static_cast<std::uint16_t>(b.canUdp.peerPort);
  a.canUdp.peerAddress = b.canUdp.localAddress;
  a.canUdp.peerPort = static_cast<std::uint16_t>(b.canUdp.localPort);
  a.canUdp.resyncAfter = b.canUdp.linkTimeout;
  return a;
}

}  // namespace

sim::BenchCellConfig benchCellConfig(const SystemConfig& config, const Scenario* scenario) {
  if (config.hal != "hardware") {
    throw ConfigError(config.file, "hal", "isc-cell plays the devices of a hal = \"hardware\" config");
  }
  const HardwareConfig& h = config.hardware;
  if (h.hapticBackend != "udp") {
    throw ConfigError(config.file, "hardware.haptic.backend",
                      "isc-cell plays the Virtuose UDP gateway only (backend = \"udp\")");
  }
  sim::BenchCellConfig b;
  b.cell = simCellParameters(config);
  b.travel = config.sim.deviceTravel;
  b.seed = config.sim.seed;
  if (scenario != nullptr) {
    b.cell.gripperQ0 = scenario->system.sim.gripperQ0;
    b.cell.cameraQ0 = scenario->system.sim.cameraQ0;
    b.cell.baseToObject = scenario->system.sim.baseToObject;
    b.hand = scenario->hand;
    for (const FaultWindow& f : scenario->faults) {
      sim::BenchFault bf;
      bf.at = f.at;
      bf.duration = f.duration;
      bf.loss = f.loss;
      bf.offset = f.offset;
      bf.delayUp = f.delayUp;
      bf.delayDown = f.delayDown;
      bf.jitter = f.jitter;
      bf.seed = f.seed;
      switch (f.kind) {
        case FaultKind::kVisionDropout: bf.kind = sim::BenchFaultKind::kVisionDropout; break;
        case FaultKind::kHapticLinkLoss: bf.kind = sim::BenchFaultKind::kHapticLinkLoss; break;
        case FaultKind::kDriveFault: bf.kind = sim::BenchFaultKind::kDriveFault; break;
        case FaultKind::kHeartbeatLoss: bf.kind = sim::BenchFaultKind::kHeartbeatLoss; break;
        case FaultKind::kDatagramLoss: bf.kind = sim::BenchFaultKind::kDatagramLoss; break;
        case FaultKind::kEstop: bf.kind = sim::BenchFaultKind::kEstop; break;
        case FaultKind::kVisionFutureTimestamp: bf.kind = sim::BenchFaultKind::kVisionFutureTimestamp; break;
        case FaultKind::kHapticDelay: bf.kind = sim::BenchFaultKind::kHapticDelay; break;
        case FaultKind::kHapticLoss: bf.kind = sim::BenchFaultKind::kHapticLoss; break;
        case FaultKind::kLoopStall:
          continue;  // the firmware's process, not a device: tools/run-bench stops it (SIGSTOP)
      }
      b.faults.push_back(bf);
    }
  }
  b.haptic = farEnd(h.haptic);
  b.gripperArm = arm(h.gripperArm);
  b.cameraArm = arm(h.cameraArm);
  b.visionShm = h.visionShm;
  b.visionGroup = h.visionWriterGroup;
  return b;
}

}  // namespace isc
