// The simulated HAL devices (drivers/sim): the behaviour the firmware tests rely on.
#include <gtest/gtest.h>

#include "drivers/sim/sim_haptic_device.hpp"
#include "drivers/sim/sim_joint_drives.hpp"
#include "drivers/sim/sim_vision_pose_source.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc::sim {
namespace {

using hal::DriveResult;
using hal::DriveStatus;
using hal::HapticCommand;
using hal::HapticLinkStatus;
using hal::HapticState;
using hal::HapticWriteResult;
using hal::VisionReading;
using hal::VisionReadStatus;
using hal::VisionSample;

TEST(SimJointDrives, GivenEnabledWhenSteppedThenFollowsTargetWithinVelocityLimit) {
  SimJointDrives drives({0.02, 1.0});
  EXPECT_EQ(drives.enable(), DriveResult::kOk);
  drives.step(0.001);
  ASSERT_TRUE(drives.read().allEnabled());
  JointVector target = JointVector::Constant(0.5);
  EXPECT_EQ(drives.writePositionTargets(target), DriveResult::kOk);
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
  SimJointDrives drives;
  EXPECT_EQ(drives.writePositionTargets(JointVector::Constant(1.0)), DriveResult::kOk);
  for (int k = 0; k < 100; ++k) drives.step(0.001);
  EXPECT_EQ(drives.read().position, JointVector::Zero());
  EXPECT_EQ(drives.writePositionTargets(JointVector::Constant(std::nan(""))), DriveResult::kRejected);
}

TEST(SimJointDrives, FaultNeedsResetThenEnable) {
  SimJointDrives drives;
  EXPECT_EQ(drives.enable(), DriveResult::kOk);
  drives.step(0.001);
  drives.injectFault(2);
  EXPECT_EQ(drives.enable(), DriveResult::kOk);
  drives.step(0.001);
  EXPECT_EQ(drives.read().status[2], DriveStatus::kFault);
  EXPECT_EQ(drives.faultReset(), DriveResult::kOk);
  drives.step(0.001);
  EXPECT_EQ(drives.read().status[2], DriveStatus::kDisabled);
  EXPECT_EQ(drives.quickStop(), DriveResult::kOk);
  drives.step(0.001);
  EXPECT_EQ(drives.read().status[0], DriveStatus::kQuickStop);
  drives.setLinkLost(true);
  EXPECT_EQ(drives.read().status[0], DriveStatus::kLinkLost);
}

TEST(SimVisionPoseSource, ReportsEachSampleOnce) {
  SimVisionPoseSource vision;
  EXPECT_EQ(vision.latest().status, VisionReadStatus::kNoSample);
  VisionSample s;
  s.sequence = 7;
  vision.publish(s);
  EXPECT_EQ(vision.latest().status, VisionReadStatus::kNewSample);
  const VisionReading again = vision.latest();
  EXPECT_EQ(again.status, VisionReadStatus::kNoNewSample);
  EXPECT_EQ(again.sample.sequence, 7u);
}

TEST(SimHapticDevice, KeepsStateAndRefusesNonFiniteForce) {
  SimHapticDevice device;
  HapticState s;
  s.position << 0.01, 0.02, 0.03, 0.4;
  s.status = HapticLinkStatus::kOk;
  device.setState(s);
  EXPECT_EQ(device.read().position[3], 0.4);
  HapticCommand c;
  c.force << 1, 2, 3, 0.1;
  EXPECT_EQ(device.write(c), HapticWriteResult::kOk);
  c.force[1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(device.write(c), HapticWriteResult::kRejected);
  EXPECT_EQ(device.lastCommand().force[1], 2.0);
}

TEST(SimulatedClock, AdvancesOnlyByHand) {
  SimulatedClock clock(10.0);
  clock.advance(0.001);
  EXPECT_DOUBLE_EQ(clock.now(), 10.001);
}

}  // namespace
}  // namespace isc::sim
