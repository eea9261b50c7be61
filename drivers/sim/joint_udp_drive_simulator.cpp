#include "drivers/sim/joint_udp_drive_simulator.hpp"

#include <array>

namespace isc::sim {

namespace w = drivers::joint_udp::wire;

JointUdpDriveSimulator::JointUdpDriveSimulator(const drivers::UdpLinkConfig& config, const hal::Clock& clock,
                                               const SimJointDrivesParams& params, const JointVector& q0)
    : link_(config, clock, w::kCommandFrame, w::kStateFrame, &w::decodeCommand), own_(params, q0), drives_(&own_) {}

JointUdpDriveSimulator::JointUdpDriveSimulator(const drivers::UdpLinkConfig& config, const hal::Clock& clock,
                                               SimJointDrives& drives)
    : link_(config, clock, w::kCommandFrame, w::kStateFrame, &w::decodeCommand), drives_(&drives) {}

void JointUdpDriveSimulator::step(double dt) noexcept {
  receiveCommands();
  drives_->step(dt);
  sendState();
}

void JointUdpDriveSimulator::receiveCommands() noexcept {
  // The drive end counts what its drives refused, as a real bridge would log it.
  auto apply = [this](hal::DriveResult r) {
    if (r != hal::DriveResult::kOk) ++refused_;
  };
  if (link_.poll()) {
    const w::CommandPayload& c = link_.latest();
    JointVector target;
    for (int i = 0; i < 6; ++i) target[i] = c.target[i];
    apply(drives_->writePositionTargets(target));
    if (c.faultResetCount != lastFaultResetCount_) {
      lastFaultResetCount_ = c.faultResetCount;
      apply(drives_->faultReset());
    } else if (c.mode == w::kModeEnable) {
      apply(drives_->enable());
    } else if (c.mode == w::kModeQuickStop) {
      apply(drives_->quickStop());
    } else {
      apply(drives_->disable());
    }
  } else if (link_.everAccepted() && !link_.linkUp()) {
    apply(drives_->quickStop());  // the drive's command watchdog
  }
}

void JointUdpDriveSimulator::sendState() noexcept {
  if (silent_) return;
  const hal::JointDriveState d = drives_->read();
  w::StatePayload s{};
  for (int i = 0; i < 6; ++i) {
    s.position[i] = d.position[i];
    s.velocity[i] = d.velocity[i];
  }
  for (std::size_t j = 0; j < hal::kJointsPerArm; ++j) {
    const hal::DriveStatus st = d.status[j] == hal::DriveStatus::kLinkLost ? hal::DriveStatus::kFault : d.status[j];
    s.status[j] = static_cast<std::uint8_t>(st);
  }
  std::array<std::uint8_t, sizeof(w::StatePayload)> bytes{};
  w::encodeState(s, bytes.data());
  if (!link_.send(bytes.data())) ++refused_;
}

}  // namespace isc::sim
