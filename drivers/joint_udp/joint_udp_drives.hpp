#pragma once
// hal::JointDrives over UDP for cells without CAN (docs/protocols.md): same framing
// and validation rules as the Virtuose link. State requests are sticky fields of
// every command datagram, so a lost datagram loses no request.
#include "drivers/common/datagram_link.hpp"
#include "drivers/joint_udp/joint_udp_wire.hpp"
#include "hal/joint_drives.hpp"

namespace isc::drivers {

class JointUdpDrives final : public hal::JointDrives {
 public:
  /// Throws std::runtime_error on socket failure (start-up only).
  JointUdpDrives(const UdpLinkConfig& config, const hal::Clock& clock);

  hal::JointDriveState read() noexcept override;
  /// Sends one command datagram with the targets and the current request.
  hal::DriveResult writePositionTargets(const JointVector& target) noexcept override;
  hal::DriveResult enable() noexcept override;
  hal::DriveResult disable() noexcept override;
  hal::DriveResult quickStop() noexcept override;
  hal::DriveResult faultReset() noexcept override;

  const LinkCounters& counters() const noexcept { return link_.counters(); }
  std::uint16_t localPort() const noexcept { return link_.localPort(); }

 private:
  const hal::Clock& clock_;
  DatagramLink<joint_udp::wire::StatePayload> link_;
  std::uint8_t mode_ = joint_udp::wire::kModeDisable;
  std::uint8_t faultResetCount_ = 0;
};

}  // namespace isc::drivers
