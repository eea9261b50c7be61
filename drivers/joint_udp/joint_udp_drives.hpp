#pragma once
// hal::JointDrives over UDP for cells without CAN (docs/protocols.md): same framing
// and validation rules as the Virtuose link. State requests are sticky fields of
// every command datagram, so a lost datagram loses no request.
#include "drivers/common/datagram_link.hpp"
#include "drivers/joint_udp/joint_udp_wire.hpp"
#include "hal/joint_drives.hpp"
#include "hal/sim/sim_joint_drives.hpp"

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

/// The drive end, bundled for tests and the simulated cell: hal::SimJointDrives
/// behind the UDP link. Watchdog: without an accepted command for linkTimeout the
/// drives quick-stop.
class JointUdpDriveSimulator {
 public:
  JointUdpDriveSimulator(const UdpLinkConfig& config, const hal::Clock& clock,
                         const hal::SimJointDrivesParams& params = {}, const JointVector& q0 = JointVector::Zero());

  /// Receives commands, advances the drives by dt (s), sends one state datagram.
  void step(double dt) noexcept;
  hal::SimJointDrives& drives() noexcept { return drives_; }
  const LinkCounters& counters() const noexcept { return link_.counters(); }
  /// Requests the drives refused and state datagrams that could not be sent.
  std::uint64_t refused() const noexcept { return refused_; }
  std::uint16_t localPort() const noexcept { return link_.localPort(); }

 private:
  DatagramLink<joint_udp::wire::CommandPayload> link_;
  hal::SimJointDrives drives_;
  std::uint8_t lastFaultResetCount_ = 0;
  std::uint64_t refused_ = 0;
};

}  // namespace isc::drivers
