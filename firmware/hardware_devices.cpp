#include "firmware/hardware_devices.hpp"

#include <algorithm>

#include <grp.h>
#include <pwd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "drivers/can/candump_recorder.hpp"
#include "drivers/can/cia402_bus.hpp"
#include "drivers/can/socketcan_transport.hpp"
#include "drivers/can/udp_can_transport.hpp"
#include "drivers/clock/monotonic_clock.hpp"
#include "drivers/joint_udp/joint_udp_drives.hpp"
#include "drivers/virtuose/virtuose_udp_device.hpp"
#ifdef ISC_HAVE_VIRTUOSE_API
#include "drivers/virtuose/virtuose_api_device.hpp"
#endif
#include "drivers/vision_shm/vision_shm_reader.hpp"

namespace isc {
namespace {

drivers::UdpLinkConfig link(const UdpEndpointConfig& e) {
  drivers::UdpLinkConfig c;
  c.localAddress = e.localAddress;
  c.localPort = static_cast<std::uint16_t>(e.localPort);
  c.peerAddress = e.peerAddress;
  c.peerPort = static_cast<std::uint16_t>(e.peerPort);
  c.linkTimeout = e.linkTimeout;
  if (!e.authKeyFile.empty()) c.key = drivers::loadLinkKey(e.authKeyFile);
  return c;
}

bool numeric(const std::string& s, unsigned long& out) {
  char* end = nullptr;
  out = std::strtoul(s.c_str(), &end, 10);
  return !s.empty() && *end == '\0';
}

/// A datagram link's counters in one line: what came, what was taken, what was lost.
void describe(std::ostringstream& out, const drivers::LinkCounters& c) {
  const std::uint64_t bad =
      c.badSize + c.badMagic + c.badChecksum + c.badVersion + c.badType + c.badAuth + c.badValue + c.tooFarAhead;
  out << "received " << c.received << " accepted " << c.accepted << " missing " << c.missing << " stale " << c.stale
      << " invalid " << bad << " wrong peer " << c.wrongPeer << " other session " << c.otherSession << " sent "
      << c.sent << " send errors " << c.sendErrors << " link lost " << c.linkLostEvents;
}

/// One arm's bus: CiA 402 over SocketCAN or CAN over UDP (cannelloni), or the UDP joint link.
struct ArmBus {
  std::unique_ptr<drivers::CanTransport> can;
  const drivers::UdpCanTransport* udpCan = nullptr;  ///< `can` when it is CAN over UDP (its counters)
  std::unique_ptr<drivers::CandumpRecorder> recorder;
  std::unique_ptr<drivers::RecordingCanTransport> recording;
  std::FILE* candump = nullptr;
  std::string candumpPath;
  std::unique_ptr<drivers::Cia402Bus> cia402;
  std::unique_ptr<drivers::JointUdpDrives> udp;

  ~ArmBus() {
    if (candump != nullptr) std::fclose(candump);
  }
  ArmBus(const ArmBus&) = delete;
  ArmBus& operator=(const ArmBus&) = delete;

  /// Writes the recorded bus; an error message, or empty.
  std::string finish() {
    if (recorder == nullptr || candump == nullptr) return {};
    std::string error;
    if (!recorder->flush(candump) || std::fflush(candump) != 0) {
      error = candumpPath + ": candump log write failed: " + std::strerror(errno);
    } else if (recorder->droppedFrames() > 0) {
      std::fprintf(stderr, "isc-firmware: %s: %zu frames did not fit the candump buffer (candump_buffer_mib)\n",
                   candumpPath.c_str(), recorder->droppedFrames());
    }
    std::fclose(candump);
    candump = nullptr;
    return error;
  }

  ArmBus(const ArmBusConfig& b, const hal::Clock& clock) {
    if (b.transport == "can") {
      drivers::Cia402BusConfig c;
      for (std::size_t i = 0; i < 6; ++i) {
        c.nodeIds[i] = static_cast<std::uint8_t>(b.nodeIds[i]);
        c.scaling[i].countsPerRad = b.countsPerRad[i];
        c.scaling[i].offset = static_cast<std::int32_t>(b.offsetCounts[i]);
        c.scaling[i].direction = b.directions[i];
      }
      c.heartbeatTimeout = b.heartbeatTimeout;
      c.consumerHeartbeatTime = b.consumerHeartbeatTime;
      c.hostHeartbeatPeriod = b.hostHeartbeatPeriod;
      c.hostNodeId = static_cast<std::uint8_t>(b.hostNodeId);
      std::string where = b.interface;
      if (b.canTransport == "udp") {
        drivers::UdpCanConfig u;
        u.localAddress = b.canUdp.localAddress;
        u.localPort = static_cast<std::uint16_t>(b.canUdp.localPort);
        u.peerAddress = b.canUdp.peerAddress;
        u.peerPort = static_cast<std::uint16_t>(b.canUdp.peerPort);
        u.resyncAfter = b.canUdp.linkTimeout;
        auto transport = std::make_unique<drivers::UdpCanTransport>(u, clock);
        udpCan = transport.get();
        can = std::move(transport);
        where = b.interface + " (CAN over UDP to " + u.peerAddress + ":" + std::to_string(u.peerPort) + ")";
      } else {
        can = std::make_unique<drivers::SocketCanTransport>(b.interface, c.nodeIds);
      }
      drivers::CanTransport* wire = can.get();
      if (!b.candumpFile.empty()) {
        // Opened now, so an unwritable path stops the start-up rather than losing the record.
        candumpPath = b.candumpFile;
        candump = std::fopen(b.candumpFile.c_str(), "w");
        if (candump == nullptr) {
          throw std::runtime_error("candump_file " + b.candumpFile + ": cannot create: " + std::strerror(errno));
        }
        recorder = std::make_unique<drivers::CandumpRecorder>(static_cast<std::size_t>(b.candumpBufferMib) << 20,
                                                              b.interface);
        recording = std::make_unique<drivers::RecordingCanTransport>(*can, *recorder, clock);
        wire = recording.get();
      }
      cia402 = std::make_unique<drivers::Cia402Bus>(c, *wire, clock);
      if (cia402->start() != hal::DriveResult::kOk) {
        throw std::runtime_error(where + ": the NMT start of the drives could not be sent");
      }
    } else {
      udp = std::make_unique<drivers::JointUdpDrives>(link(b.udp), clock);
    }
  }
  hal::JointDrives& drives() { return cia402 ? static_cast<hal::JointDrives&>(*cia402) : *udp; }

  void report(std::ostringstream& out) const {
    if (udp) {
      describe(out, udp->counters());
      return;
    }
    if (udpCan != nullptr) {
      const drivers::UdpCanCounters& c = udpCan->counters();
      out << "datagrams received " << c.datagramsReceived << " accepted " << c.datagramsAccepted << " missing "
          << c.missing << " stale " << c.stale << " malformed " << c.malformed << " wrong peer " << c.wrongPeer
          << ", ";
    }
    const drivers::Cia402BusCounters& b = cia402->counters();
    out << "frames received " << b.framesReceived << " sent " << b.framesSent << " send errors " << b.sendErrors
        << " heartbeats " << b.heartbeatsReceived << " heartbeat timeouts " << b.heartbeatTimeouts << " EMCY "
        << b.emcyReceived;
  }
};

}  // namespace

uid_t resolveUser(const std::string& nameOrId, const std::string& key) {
  unsigned long id = 0;
  if (numeric(nameOrId, id)) return static_cast<uid_t>(id);
  passwd pw{};
  passwd* found = nullptr;
  std::vector<char> buffer(16384);
  if (getpwnam_r(nameOrId.c_str(), &pw, buffer.data(), buffer.size(), &found) != 0 || found == nullptr) {
    throw std::runtime_error(key + ": no such user '" + nameOrId + "'");
  }
  return found->pw_uid;
}

gid_t resolveGroup(const std::string& nameOrId, const std::string& key) {
  unsigned long id = 0;
  if (numeric(nameOrId, id)) return static_cast<gid_t>(id);
  group gr{};
  group* found = nullptr;
  std::vector<char> buffer(16384);
  if (getgrnam_r(nameOrId.c_str(), &gr, buffer.data(), buffer.size(), &found) != 0 || found == nullptr) {
    throw std::runtime_error(key + ": no such group '" + nameOrId + "'");
  }
  return found->gr_gid;
}

struct HardwareDevices::Impl {
  drivers::MonotonicClock clock;
  std::unique_ptr<hal::HapticDevice> haptic;
  const drivers::VirtuoseUdpDevice* hapticUdp = nullptr;  ///< `haptic` when it is the UDP gateway (its counters)
  std::unique_ptr<ArmBus> gripper;
  std::unique_ptr<ArmBus> camera;
  std::unique_ptr<drivers::VisionShmReader> vision;
};

HardwareDevices::HardwareDevices(const HardwareConfig& config, const ControllerConfig& controller)
    : impl_(std::make_unique<Impl>()) {
  if (config.hapticBackend == "virtuose_api") {
#ifdef ISC_HAVE_VIRTUOSE_API
    drivers::VirtuoseApiConfig a;
    a.address = config.virtuoseApiAddress;
    a.timeStep = 0.001;
    a.maxForce = config.maxForce;
    a.maxTorque = config.maxTorque;
    a.couplingAtDevice = controller.couplingAtDevice;
    a.coupling = controller.master;
    a.pspm = controller.pspm;  // PSPM runs on a.coupling at a.timeStep
    impl_->haptic = std::make_unique<drivers::VirtuoseApiDevice>(a, impl_->clock);
#else
    // The config parser refuses it already in such a build; a second guard, not a path.
    throw std::runtime_error("hardware.haptic.backend: \"virtuose_api\" is not built into this isc-firmware");
#endif
  } else {
    drivers::VirtuoseUdpConfig v;
    v.link = link(config.haptic);
    v.maxForce = config.maxForce;
    v.maxTorque = config.maxTorque;
    if (controller.couplingAtDevice) {
      // The gateway renders the coupling with these, sent in every command (docs/protocols.md);
      // its clamp is the tighter of the coupling's and the driver's force limits.
      v.coupling.atDevice = true;
      v.coupling.stiffness = controller.master.K_M;
      v.coupling.damping = controller.master.B_M;
      for (int i = 0; i < hal::kHapticDofs; ++i) {
        v.coupling.maxForce[i] = std::min(controller.master.tau_max[i], i < 3 ? config.maxForce : config.maxTorque);
      }
      v.coupling.maxEnergy = controller.pspm.E_max;
      v.coupling.initialEnergy = controller.pspm.E_0;
    }
    auto udp = std::make_unique<drivers::VirtuoseUdpDevice>(v, impl_->clock);
    impl_->hapticUdp = udp.get();
    impl_->haptic = std::move(udp);
  }
  impl_->gripper = std::make_unique<ArmBus>(config.gripperArm, impl_->clock);
  impl_->camera = std::make_unique<ArmBus>(config.cameraArm, impl_->clock);
  drivers::VisionShmReaderConfig r;
  r.name = config.visionShm;
  r.maxAttempts = config.visionAttempts;
  r.writer.uid = resolveUser(config.visionWriterUser, "hardware.vision.writer_user");
  r.writer.gid = resolveGroup(config.visionWriterGroup, "hardware.vision.writer_group");
  impl_->vision = std::make_unique<drivers::VisionShmReader>(r);
}

HardwareDevices::~HardwareDevices() = default;

hal::Devices HardwareDevices::devices() noexcept {
  return {*impl_->haptic, impl_->gripper->drives(), impl_->camera->drives(), *impl_->vision, impl_->clock};
}

std::string HardwareDevices::maintain() { return impl_->vision->maintain(); }

std::string HardwareDevices::linkReport() const {
  std::ostringstream out;
  out << "links: haptic ";
  if (impl_->hapticUdp != nullptr) {
    describe(out, impl_->hapticUdp->counters());
  } else {
    out << "(vendor API)";
  }
  out << "; gripper_arm ";
  impl_->gripper->report(out);
  out << "; camera_arm ";
  impl_->camera->report(out);
  return out.str();
}

std::string HardwareDevices::finish() {
  std::string errors;
  for (ArmBus* arm : {impl_->gripper.get(), impl_->camera.get()}) {
    const std::string e = arm->finish();
    if (!e.empty()) errors += (errors.empty() ? "" : "; ") + e;
  }
  return errors;
}

}  // namespace isc
