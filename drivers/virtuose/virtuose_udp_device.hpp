#pragma once
// hal::HapticDevice over the Virtuose UDP link (docs/protocols.md). The PC end:
// receives state datagrams, sends command datagrams.
#include "drivers/common/datagram_link.hpp"
#include "drivers/virtuose/virtuose_wire.hpp"
#include "hal/haptic_device.hpp"

namespace isc::drivers {

struct VirtuoseUdpConfig {
  UdpLinkConfig link{};
  double maxForce = 15.0;  ///< |force| bound on DOFs 0..2 (N); larger commands are clamped
  double maxTorque = 1.0;  ///< |torque| bound on DOF 3 (Nm)
};

class VirtuoseUdpDevice final : public hal::HapticDevice {
 public:
  /// Opens and binds the socket; throws std::invalid_argument for a bad configuration and
  /// std::runtime_error when the socket cannot be opened (start-up only).
  VirtuoseUdpDevice(const VirtuoseUdpConfig& config, const hal::Clock& clock);

  /// Drains the socket (bounded) and returns the newest accepted state; status is
  /// linkLost when none was accepted within link.linkTimeout.
  hal::HapticState read() noexcept override;
  /// Clamps to maxForce/maxTorque and sends; forces are flagged enabled only when the
  /// command asks for them and the last accepted state had the deadman held and no e-stop.
  hal::HapticWriteResult write(const hal::HapticCommand& command) noexcept override;

  const LinkCounters& counters() const noexcept { return link_.counters(); }
  std::uint16_t localPort() const noexcept { return link_.localPort(); }

 private:
  VirtuoseUdpConfig config_;
  const hal::Clock& clock_;
  DatagramLink<virtuose::wire::StatePayload> link_;
};

}  // namespace isc::drivers
