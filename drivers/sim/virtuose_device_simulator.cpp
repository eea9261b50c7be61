#include "drivers/sim/virtuose_device_simulator.hpp"

#include <array>

namespace isc::sim {

namespace w = drivers::virtuose::wire;

VirtuoseDeviceSimulator::VirtuoseDeviceSimulator(const drivers::UdpLinkConfig& config, const hal::Clock& clock)
    : link_(config, clock, w::kCommandFrame, w::kStateFrame, &w::decodeCommand) {}

bool VirtuoseDeviceSimulator::publish(const hal::HapticVector& position, const hal::HapticVector& velocity,
                                      hal::HapticButtons buttons, bool fault) noexcept {
  w::StatePayload s{};
  for (int i = 0; i < hal::kHapticDofs; ++i) {
    s.position[i] = position[i];
    s.velocity[i] = velocity[i];
  }
  s.buttons = (buttons.deadman ? w::kButtonDeadman : 0u) | (buttons.estop ? w::kButtonEstop : 0u);
  s.deviceStatus = fault ? w::kDeviceFault : w::kDeviceOk;
  std::array<std::uint8_t, sizeof(w::StatePayload)> bytes{};
  w::encodeState(s, bytes.data());
  return link_.send(bytes.data());
}

hal::HapticVector VirtuoseDeviceSimulator::appliedForce() const noexcept {
  hal::HapticVector f = hal::HapticVector::Zero();
  if (!link_.linkUp() || (link_.latest().flags & w::kFlagForcesEnabled) == 0) return f;
  for (int i = 0; i < hal::kHapticDofs; ++i) f[i] = link_.latest().force[i];
  return f;
}

}  // namespace isc::sim
