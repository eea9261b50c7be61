#include "drivers/virtuose/virtuose_udp_device.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace isc::drivers {

namespace w = virtuose::wire;

VirtuoseUdpDevice::VirtuoseUdpDevice(const VirtuoseUdpConfig& config, const hal::Clock& clock)
    : config_(config), clock_(clock), link_(config.link, clock, w::kStateFrame, w::kCommandFrame, &w::decodeState) {
  if (!(config.maxForce > 0.0) || !(config.maxTorque > 0.0) || !std::isfinite(config.maxForce) ||
      !std::isfinite(config.maxTorque)) {
    throw std::invalid_argument("VirtuoseUdpDevice: maxForce and maxTorque must be finite and > 0");
  }
  if (config.coupling.atDevice) {
    // The device end refuses a datagram out of these ranges (every one, and silently for the
    // operator): refuse the configuration at start-up instead.
    w::CommandPayload probe = couplingPayload(hal::HapticVector::Zero(), false);
    if (const w::CommandReject r = w::checkCommand(probe); r != w::CommandReject::kNone) {
      throw std::invalid_argument(std::string("VirtuoseUdpDevice: the coupling's parameters are out of the wire's "
                                              "range (") + w::toString(r) + ")");
    }
  }
}

virtuose::wire::CommandPayload VirtuoseUdpDevice::couplingPayload(const hal::HapticVector& setPoint,
                                                                  bool armed) const noexcept {
  const VirtuoseDeviceCoupling& k = config_.coupling;
  w::CommandPayload c{};
  c.mode = w::kModeCoupling;
  c.flags = armed ? w::kFlagForcesEnabled : 0u;
  for (int i = 0; i < hal::kHapticDofs; ++i) {
    c.setPoint[i] = std::clamp(setPoint[i], -w::kMaxSetPoint, w::kMaxSetPoint);
    c.stiffness[i] = k.stiffness[i];
    c.damping[i] = k.damping[i];
    c.maxForce[i] = k.maxForce[i];
  }
  c.maxEnergy = k.maxEnergy;
  c.initialEnergy = k.initialEnergy;
  return c;
}

hal::HapticState VirtuoseUdpDevice::read() noexcept {
  link_.poll();
  hal::HapticState s;
  s.timestamp = link_.everAccepted() ? link_.lastAcceptTime() : clock_.now();
  if (link_.everAccepted()) {
    const w::StatePayload& p = link_.latest();
    for (int i = 0; i < hal::kHapticDofs; ++i) {
      s.position[i] = p.position[i];
      s.velocity[i] = p.velocity[i];
    }
    s.buttons.deadman = (p.buttons & w::kButtonDeadman) != 0;
    s.buttons.estop = (p.buttons & w::kButtonEstop) != 0;
    s.sequence = link_.lastSequence();
    s.status = p.deviceStatus == w::kDeviceFault ? hal::HapticLinkStatus::kFault : hal::HapticLinkStatus::kOk;
    s.roundTripDelay = link_.roundTrip();
  }
  if (!link_.linkUp()) s.status = hal::HapticLinkStatus::kLinkLost;
  return s;
}

hal::HapticWriteResult VirtuoseUdpDevice::write(const hal::HapticCommand& command) noexcept {
  if (!command.force.allFinite()) return hal::HapticWriteResult::kRejected;
  const bool armed = command.forcesEnabled && link_.linkUp() && (link_.latest().buttons & w::kButtonDeadman) != 0 &&
                     (link_.latest().buttons & w::kButtonEstop) == 0;
  std::array<std::uint8_t, sizeof(w::CommandPayload)> bytes{};
  if (config_.coupling.atDevice) {
    if (!command.setPoint.allFinite()) return hal::HapticWriteResult::kRejected;
    w::encodeCommand(couplingPayload(command.setPoint, armed), bytes.data());
    return link_.send(bytes.data()) ? hal::HapticWriteResult::kOk : hal::HapticWriteResult::kIoError;
  }
  w::CommandPayload c{};
  for (int i = 0; i < hal::kHapticDofs; ++i) {
    const double bound = i < 3 ? config_.maxForce : config_.maxTorque;
    c.force[i] = armed ? std::clamp(command.force[i], -bound, bound) : 0.0;  // disabled means zero, twice over
  }
  c.flags = armed ? w::kFlagForcesEnabled : 0u;
  w::encodeCommand(c, bytes.data());
  return link_.send(bytes.data()) ? hal::HapticWriteResult::kOk : hal::HapticWriteResult::kIoError;
}

}  // namespace isc::drivers
