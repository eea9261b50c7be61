#pragma once
// The drive end of the joint UDP link (drivers/joint_udp), bundled for tests, the bench and
// the simulated cell: sim::SimJointDrives behind the link. Watchdog: without an accepted
// command for linkTimeout the drives quick-stop, as a real bridge's must.
#include "drivers/common/datagram_link.hpp"
#include "drivers/joint_udp/joint_udp_wire.hpp"
#include "drivers/sim/sim_joint_drives.hpp"

namespace isc::sim {

class JointUdpDriveSimulator {
 public:
  JointUdpDriveSimulator(const drivers::UdpLinkConfig& config, const hal::Clock& clock,
                         const SimJointDrivesParams& params = {}, const JointVector& q0 = JointVector::Zero());
  /// In front of drives someone else advances (the simulated cell's arm, isc-cell).
  JointUdpDriveSimulator(const drivers::UdpLinkConfig& config, const hal::Clock& clock, SimJointDrives& drives);

  /// Receives commands, advances the drives by dt (s), sends one state datagram.
  void step(double dt) noexcept;
  /// step()'s halves around an outside advance of the drives: the commands in, the state out.
  void receiveCommands() noexcept;
  void sendState() noexcept;
  /// The state datagram of this period lost on the wire (its sequence number used, nothing sent).
  void loseState() noexcept { link_.skipSequence(); }
  SimJointDrives& drives() noexcept { return *drives_; }
  bool commandLinkUp() const noexcept { return link_.linkUp(); }
  /// While set, nothing is sent (the bridge silent, a cut cable); commands are still read.
  void setSilent(bool silent) noexcept { silent_ = silent; }
  const drivers::LinkCounters& counters() const noexcept { return link_.counters(); }
  /// Requests the drives refused and state datagrams that could not be sent.
  std::uint64_t refused() const noexcept { return refused_; }
  std::uint16_t localPort() const noexcept { return link_.localPort(); }

 private:
  drivers::DatagramLink<drivers::joint_udp::wire::CommandPayload> link_;
  SimJointDrives own_;
  SimJointDrives* drives_;
  bool silent_ = false;
  std::uint8_t lastFaultResetCount_ = 0;
  std::uint64_t refused_ = 0;
};

}  // namespace isc::sim
