#include "drivers/joint_udp/joint_udp_drives.hpp"

#include <array>

namespace isc::drivers {

namespace w = joint_udp::wire;

// The status byte numbering is hal::DriveStatus's (linkLost is decided on the host).
static_assert(static_cast<std::uint8_t>(hal::DriveStatus::kDisabled) == w::kDisabled);
static_assert(static_cast<std::uint8_t>(hal::DriveStatus::kEnabled) == w::kEnabled);
static_assert(static_cast<std::uint8_t>(hal::DriveStatus::kFault) == w::kFault);
static_assert(static_cast<std::uint8_t>(hal::DriveStatus::kQuickStop) == w::kQuickStop);

JointUdpDrives::JointUdpDrives(const UdpLinkConfig& config, const hal::Clock& clock)
    : clock_(clock), link_(config, clock, w::kStateFrame, w::kCommandFrame, &w::decodeState) {}

hal::JointDriveState JointUdpDrives::read() noexcept {
  link_.poll();
  hal::JointDriveState s;
  s.timestamp = link_.everAccepted() ? link_.lastAcceptTime() : clock_.now();
  if (link_.everAccepted()) {
    const w::StatePayload& p = link_.latest();
    for (int i = 0; i < 6; ++i) {
      s.position[i] = p.position[i];
      s.velocity[i] = p.velocity[i];
    }
    for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
      s.status[j] = static_cast<hal::DriveStatus>(p.status[j]);  // same numbering, validated by decodeState
    }
  }
  s.roundTripDelay = link_.roundTrip();
  if (!link_.linkUp()) s.status.fill(hal::DriveStatus::kLinkLost);
  return s;
}

hal::DriveResult JointUdpDrives::writePositionTargets(const JointVector& target) noexcept {
  if (!target.allFinite()) return hal::DriveResult::kRejected;
  w::CommandPayload c{};
  for (int i = 0; i < 6; ++i) c.target[i] = target[i];
  c.mode = mode_;
  c.faultResetCount = faultResetCount_;
  std::array<std::uint8_t, sizeof(w::CommandPayload)> bytes{};
  w::encodeCommand(c, bytes.data());
  return link_.send(bytes.data()) ? hal::DriveResult::kOk : hal::DriveResult::kIoError;
}

hal::DriveResult JointUdpDrives::enable() noexcept {
  mode_ = w::kModeEnable;
  return hal::DriveResult::kOk;
}
hal::DriveResult JointUdpDrives::disable() noexcept {
  mode_ = w::kModeDisable;
  return hal::DriveResult::kOk;
}
hal::DriveResult JointUdpDrives::quickStop() noexcept {
  mode_ = w::kModeQuickStop;
  return hal::DriveResult::kOk;
}
hal::DriveResult JointUdpDrives::faultReset() noexcept {
  ++faultResetCount_;
  mode_ = w::kModeDisable;  // a reset drive comes back disabled; enable() is explicit
  return hal::DriveResult::kOk;
}

}  // namespace isc::drivers
