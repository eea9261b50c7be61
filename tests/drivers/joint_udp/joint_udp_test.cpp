// Joint drives over UDP: bring-up, cyclic following, fault and reset, the drive-side
// watchdog, and the faulty proxy on the state path.
#include <gtest/gtest.h>

#include <memory>

#include "drivers/joint_udp/joint_udp_drives.hpp"
#include "drivers/sim/joint_udp_drive_simulator.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "tests/support/udp_proxy.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc::drivers {
namespace {

using Action = test::UdpProxy::Action;
constexpr double kDt = 0.001;
constexpr double kTimeout = 0.02;

class JointUdpLink : public ::testing::Test {
 protected:
  void SetUp() override {
    UdpLinkConfig pc;
    pc.peerPort = proxy.driverFacingPort();
    pc.linkTimeout = kTimeout;
    drives = std::make_unique<JointUdpDrives>(pc, clock);
    UdpLinkConfig dev;
    dev.peerPort = proxy.deviceFacingPort();
    dev.linkTimeout = kTimeout;
    sim = std::make_unique<sim::JointUdpDriveSimulator>(dev, clock, sim::SimJointDrivesParams{0.01, 2.0});
    proxy.connect(sim->localPort(), drives->localPort());
  }

  /// One 1 kHz cycle: read → (step) → write on the PC, then the drives' cycle.
  hal::JointDriveState tick(const JointVector& target) {
    const hal::JointDriveState s = drives->read();
    EXPECT_EQ(drives->writePositionTargets(target), hal::DriveResult::kOk);
    proxy.pump();
    sim->step(kDt);
    proxy.pump(1);
    clock.advance(kDt);
    return s;
  }

  sim::SimulatedClock clock{5.0};
  test::UdpProxy proxy;
  std::unique_ptr<JointUdpDrives> drives;
  std::unique_ptr<sim::JointUdpDriveSimulator> sim;
};

bool all(const hal::JointDriveState& s, hal::DriveStatus status) {
  for (const hal::DriveStatus d : s.status) {
    if (d != status) return false;
  }
  return true;
}

TEST_F(JointUdpLink, BringUpThenTargetIsFollowed) {
  EXPECT_TRUE(all(drives->read(), hal::DriveStatus::kLinkLost));
  JointVector target = JointVector::Zero();
  hal::JointDriveState s;
  for (int k = 0; k < 5; ++k) s = tick(target);
  EXPECT_TRUE(all(s, hal::DriveStatus::kDisabled));
  EXPECT_EQ(drives->enable(), hal::DriveResult::kOk);
  for (int k = 0; k < 5; ++k) s = tick(target);
  ASSERT_TRUE(s.allEnabled());
  target << 0.1, -0.2, 0.3, -0.1, 0.05, 0.2;
  for (int k = 0; k < 300; ++k) s = tick(target);
  EXPECT_LT((s.position - target).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT(drives->counters().accepted, 290u);
}

TEST_F(JointUdpLink, FaultThenResetThenEnable) {
  EXPECT_EQ(drives->enable(), hal::DriveResult::kOk);
  JointVector q = JointVector::Zero();
  for (int k = 0; k < 5; ++k) tick(q);
  sim->drives().injectFault(4);
  hal::JointDriveState s;
  for (int k = 0; k < 3; ++k) s = tick(q);
  EXPECT_EQ(s.status[4], hal::DriveStatus::kFault);
  EXPECT_EQ(s.status[0], hal::DriveStatus::kEnabled);
  EXPECT_EQ(drives->faultReset(), hal::DriveResult::kOk);
  for (int k = 0; k < 3; ++k) s = tick(q);
  EXPECT_TRUE(all(s, hal::DriveStatus::kDisabled));
  EXPECT_EQ(drives->enable(), hal::DriveResult::kOk);
  for (int k = 0; k < 3; ++k) s = tick(q);
  EXPECT_TRUE(s.allEnabled());
  EXPECT_EQ(drives->quickStop(), hal::DriveResult::kOk);
  for (int k = 0; k < 3; ++k) s = tick(q);
  EXPECT_TRUE(all(s, hal::DriveStatus::kQuickStop));
}

TEST_F(JointUdpLink, LinkLossIsReportedAndTheDrivesQuickStopThemselves) {
  EXPECT_EQ(drives->enable(), hal::DriveResult::kOk);
  JointVector q = JointVector::Zero();
  for (int k = 0; k < 5; ++k) tick(q);
  proxy.setBlackhole(true);  // drive → PC lost
  hal::JointDriveState s;
  for (int k = 0; k < 30; ++k) s = tick(q);
  EXPECT_TRUE(all(s, hal::DriveStatus::kLinkLost));
  EXPECT_EQ(drives->counters().linkLostEvents, 1u);
  EXPECT_LT(s.timestamp, clock.now() - kTimeout);  // the age of the last state
  proxy.setBlackhole(false);
  for (int k = 0; k < 3; ++k) s = tick(q);
  EXPECT_TRUE(s.allEnabled());

  // PC → drive lost: the drive-side watchdog quick-stops.
  for (int k = 0; k < 30; ++k) {
    drives->read();
    sim->step(kDt);
    proxy.pump(1);
    clock.advance(kDt);
  }
  s = test::readUntil([&] { return drives->read(); },
                      [](const hal::JointDriveState& r) { return r.status[0] == hal::DriveStatus::kQuickStop; });
  EXPECT_TRUE(all(s, hal::DriveStatus::kQuickStop));
}

TEST_F(JointUdpLink, FaultyStatePathNeverAppliesBadData) {
  EXPECT_EQ(drives->enable(), hal::DriveResult::kOk);
  JointVector q = JointVector::Zero();
  for (int k = 0; k < 5; ++k) tick(q);
  const std::uint64_t before = drives->counters().accepted;
  proxy.script({Action::kCorrupt, Action::kDuplicate, Action::kHold, Action::kForward});
  for (int k = 0; k < 4; ++k) tick(q);
  proxy.releaseHeld();
  hal::JointDriveState s = test::readUntil([&] { return drives->read(); },
                                           [&](const hal::JointDriveState&) { return drives->counters().stale >= 2; });
  const LinkCounters& c = drives->counters();
  EXPECT_EQ(c.badChecksum, 1u);
  EXPECT_EQ(c.stale, 2u);  // the duplicate and the late held one
  EXPECT_EQ(c.missing, 2u);  // skipped when their successors came: the corrupt one and the held one
  // The state sent at the end of the last warm-up tick, the duplicated one once, the forwarded one.
  EXPECT_EQ(c.accepted - before, 3u);
  EXPECT_TRUE(s.allEnabled());
  EXPECT_EQ(drives->writePositionTargets(JointVector::Constant(std::nan(""))), hal::DriveResult::kRejected);
}

TEST_F(JointUdpLink, TicksDoNotAllocate) {
  EXPECT_EQ(drives->enable(), hal::DriveResult::kOk);
  JointVector q = JointVector::Constant(0.01);
  test::NoAllocGuard guard;
  for (int k = 0; k < 200; ++k) tick(q);
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace isc::drivers
