#pragma once
// hal::HapticDevice over the Virtuose UDP link (docs/protocols.md). The PC end:
// receives state datagrams, sends command datagrams.
#include "drivers/common/datagram_link.hpp"
#include "drivers/virtuose/virtuose_wire.hpp"
#include "hal/haptic_device.hpp"

namespace isc::drivers {

/// The coupling the device end renders when the firmware runs it there ([haptics] coupling =
/// "device", docs/haptics.md): sent in every command datagram with the set-point.
struct VirtuoseDeviceCoupling {
  bool atDevice = false;  ///< false: force mode (the firmware's τ, as before)
  hal::HapticVector stiffness = hal::HapticVector::Constant(150.0);  ///< K_M (N/m ×3, N·m/rad)
  hal::HapticVector damping = hal::HapticVector::Constant(5.0);      ///< B_M (N·s/m ×3, N·m·s/rad)
  hal::HapticVector maxForce = hal::HapticVector::Constant(30.0);    ///< τ_max (N ×3, N·m)
  double maxEnergy = 0.5;      ///< E_max (J)
  double initialEnergy = 0.0;  ///< E(0) (J)
};

struct VirtuoseUdpConfig {
  UdpLinkConfig link{};
  double maxForce = 15.0;  ///< |force| bound on DOFs 0..2 (N); larger commands are clamped
  double maxTorque = 1.0;  ///< |torque| bound on DOF 3 (Nm)
  VirtuoseDeviceCoupling coupling{};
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
  /// With the coupling at the device, sends the set-point (clamped to the wire's range) and
  /// the coupling's parameters instead of the force; a non-finite set-point is rejected.
  hal::HapticWriteResult write(const hal::HapticCommand& command) noexcept override;

  const LinkCounters& counters() const noexcept { return link_.counters(); }
  std::uint16_t localPort() const noexcept { return link_.localPort(); }

 private:
  virtuose::wire::CommandPayload couplingPayload(const hal::HapticVector& setPoint, bool armed) const noexcept;

  VirtuoseUdpConfig config_;
  const hal::Clock& clock_;
  DatagramLink<virtuose::wire::StatePayload> link_;
};

}  // namespace isc::drivers
