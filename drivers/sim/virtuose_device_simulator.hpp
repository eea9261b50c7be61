#pragma once
// The device end of the Virtuose UDP link, bundled so the firmware and the tests run
// without the Haption hardware. It publishes the handle state the caller sets and
// applies the same validation to the commands it receives. The two DOFs the firmware
// does not use are not modelled (the real device side holds them with a spring).
#include "drivers/common/datagram_link.hpp"
#include "drivers/virtuose/virtuose_wire.hpp"
#include "hal/haptic_device.hpp"

namespace isc::sim {

class VirtuoseDeviceSimulator {
 public:
  /// config.peerPort is the PC driver's port; throws on socket failure.
  VirtuoseDeviceSimulator(const drivers::UdpLinkConfig& config, const hal::Clock& clock);

  /// Sends one state datagram (position m/rad, velocity m/s/rad/s, buttons, fault).
  bool publish(const hal::HapticVector& position, const hal::HapticVector& velocity, hal::HapticButtons buttons,
               bool fault) noexcept;
  /// The state datagram of this period lost on the wire (its sequence number used, nothing sent).
  void losePublish() noexcept { link_.skipSequence(); }
  /// Drains received commands; true if a new one was accepted.
  bool poll() noexcept { return link_.poll(); }
  /// Last accepted force (N, Nm), zero when the command was not flagged enabled.
  hal::HapticVector appliedForce() const noexcept;
  bool commandLinkUp() const noexcept { return link_.linkUp(); }

  const drivers::LinkCounters& counters() const noexcept { return link_.counters(); }
  std::uint32_t session() const noexcept { return link_.session(); }
  std::uint16_t localPort() const noexcept { return link_.localPort(); }

 private:
  drivers::DatagramLink<drivers::virtuose::wire::CommandPayload> link_;
};

}  // namespace isc::sim
