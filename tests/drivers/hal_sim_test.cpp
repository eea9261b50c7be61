// The hal/ simulated backends and mocks: the behaviour the firmware tests rely on.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "drivers/clock/monotonic_clock.hpp"
#include "hal/mocks/mock_clock.hpp"
#include "hal/mocks/mock_haptic_device.hpp"
#include "hal/mocks/mock_joint_drives.hpp"
#include "hal/mocks/mock_vision_pose_source.hpp"
#include "drivers/sim/sim_haptic_device.hpp"
#include "drivers/sim/sim_joint_drives.hpp"
#include "drivers/sim/sim_vision_pose_source.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc::hal {
namespace {

using ::testing::Return;

TEST(SimJointDrives, GivenEnabledWhenSteppedThenFollowsTargetWithinVelocityLimit) {
  sim::SimJointDrives drives({0.02, 1.0});
  EXPECT_EQ(drives.enable(), hal::DriveResult::ok);
  drives.step(0.001);
  ASSERT_TRUE(drives.read().allEnabled());
  JointVector target = JointVector::Constant(0.5);
  EXPECT_EQ(drives.writePositionTargets(target), hal::DriveResult::ok);
  test::NoAllocGuard guard;
  double maxSpeed = 0.0;
  for (int k = 0; k < 2000; ++k) {
    drives.step(0.001);
    maxSpeed = std::max(maxSpeed, drives.read().velocity.cwiseAbs().maxCoeff());
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_LE(maxSpeed, 1.0 + 1e-12);
  EXPECT_NEAR(drives.read().position[0], 0.5, 1e-6);
}

TEST(SimJointDrives, GivenDisabledWhenTargetWrittenThenHolds) {
  sim::SimJointDrives drives;
  EXPECT_EQ(drives.writePositionTargets(JointVector::Constant(1.0)), hal::DriveResult::ok);
  for (int k = 0; k < 100; ++k) drives.step(0.001);
  EXPECT_EQ(drives.read().position, JointVector::Zero());
  EXPECT_EQ(drives.writePositionTargets(JointVector::Constant(std::nan(""))), DriveResult::rejected);
}

TEST(SimJointDrives, FaultNeedsResetThenEnable) {
  sim::SimJointDrives drives;
  EXPECT_EQ(drives.enable(), hal::DriveResult::ok);
  drives.step(0.001);
  drives.injectFault(2);
  EXPECT_EQ(drives.enable(), hal::DriveResult::ok);
  drives.step(0.001);
  EXPECT_EQ(drives.read().status[2], DriveStatus::fault);
  EXPECT_EQ(drives.faultReset(), hal::DriveResult::ok);
  drives.step(0.001);
  EXPECT_EQ(drives.read().status[2], DriveStatus::disabled);
  EXPECT_EQ(drives.quickStop(), hal::DriveResult::ok);
  drives.step(0.001);
  EXPECT_EQ(drives.read().status[0], DriveStatus::quickStop);
  drives.setLinkLost(true);
  EXPECT_EQ(drives.read().status[0], DriveStatus::linkLost);
}

TEST(SimVisionPoseSource, ReportsEachSampleOnce) {
  sim::SimVisionPoseSource vision;
  EXPECT_EQ(vision.latest().status, VisionReadStatus::noSample);
  VisionSample s;
  s.sequence = 7;
  vision.publish(s);
  EXPECT_EQ(vision.latest().status, VisionReadStatus::newSample);
  const VisionReading again = vision.latest();
  EXPECT_EQ(again.status, VisionReadStatus::noNewSample);
  EXPECT_EQ(again.sample.sequence, 7u);
}

TEST(SimHapticDevice, KeepsStateAndRefusesNonFiniteForce) {
  sim::SimHapticDevice device;
  HapticState s;
  s.position << 0.01, 0.02, 0.03, 0.4;
  s.status = HapticLinkStatus::ok;
  device.setState(s);
  EXPECT_EQ(device.read().position[3], 0.4);
  HapticCommand c;
  c.force << 1, 2, 3, 0.1;
  EXPECT_EQ(device.write(c), HapticWriteResult::ok);
  c.force[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(device.write(c), HapticWriteResult::rejected);
  EXPECT_EQ(device.lastCommand().force[1], 2.0);
}

TEST(SimulatedClock, AdvancesOnlyByHand) {
  sim::SimulatedClock clock(10.0);
  clock.advance(0.001);
  EXPECT_DOUBLE_EQ(clock.now(), 10.001);
}

TEST(MonotonicClock, NeverGoesBackwardsAndDoesNotAllocate) {
  const drivers::MonotonicClock clock;
  test::NoAllocGuard guard;
  double previous = clock.now();
  bool monotonic = true;
  for (int k = 0; k < 10000; ++k) {
    const double t = clock.now();
    monotonic = monotonic && t >= previous;
    previous = t;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_TRUE(monotonic);
  EXPECT_GT(previous, 0.0);
}

TEST(HalMocks, AreUsableThroughTheInterfaces) {
  MockClock clock;
  MockHapticDevice haptic;
  MockJointDrives drives;
  MockVisionPoseSource vision;
  EXPECT_CALL(clock, now()).WillOnce(Return(1.5));
  EXPECT_CALL(haptic, write(::testing::_)).WillOnce(Return(HapticWriteResult::ioError));
  EXPECT_CALL(drives, enable()).WillOnce(Return(DriveResult::ok));
  EXPECT_CALL(vision, latest()).WillOnce(Return(VisionReading{}));
  const Clock& c = clock;
  HapticDevice& h = haptic;
  JointDrives& d = drives;
  VisionPoseSource& v = vision;
  EXPECT_EQ(c.now(), 1.5);
  EXPECT_EQ(h.write({}), HapticWriteResult::ioError);
  EXPECT_EQ(d.enable(), DriveResult::ok);
  EXPECT_EQ(v.latest().status, VisionReadStatus::noSample);
}

}  // namespace
}  // namespace isc::hal
