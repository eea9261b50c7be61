// The tick against GoogleMock HALs, GIVEN / WHEN / THEN: what the loop asks of each
// device, tick by tick.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "firmware/loop/firmware_loop.hpp"
#include "hal/mocks/mock_haptic_device.hpp"
#include "hal/mocks/mock_joint_drives.hpp"
#include "hal/mocks/mock_vision_pose_source.hpp"
#include "drivers/sim/simulated_clock.hpp"

namespace isc {
namespace {

using ::testing::_;
using ::testing::AnyNumber;
using ::testing::NiceMock;
using ::testing::Return;
using ::testing::Truly;

hal::JointDriveState enabledAt(const JointVector& q) {
  hal::JointDriveState s;
  s.position = q;
  s.status.fill(hal::DriveStatus::kEnabled);
  return s;
}

class MockedTick : public ::testing::Test {
 protected:
  SystemConfig config = defaultSystemConfig();
  NiceMock<hal::MockHapticDevice> haptic;
  NiceMock<hal::MockJointDrives> gripper;
  NiceMock<hal::MockJointDrives> camera;
  NiceMock<hal::MockVisionPoseSource> vision;
  sim::SimulatedClock clock;
  hal::HapticState hapticState;

  void SetUp() override {
    config.telemetry.enabled = false;
    hapticState.status = hal::HapticLinkStatus::kOk;
    hapticState.buttons.deadman = true;
    ON_CALL(haptic, read()).WillByDefault([this] { return hapticState; });
    ON_CALL(gripper, read()).WillByDefault(Return(enabledAt(config.sim.gripperQ0)));
    ON_CALL(camera, read()).WillByDefault(Return(enabledAt(config.sim.cameraQ0)));
    hal::VisionReading reading;
    reading.status = hal::VisionReadStatus::kNewSample;
    reading.sample.cToQuality = reading.sample.cTgQuality = hal::PoseQuality::kOk;
    reading.sample.cTo.p = Vec3(0.0, 0.2, 0.9);
    reading.sample.cTg.p = Vec3(0.1, -0.2, 0.8);
    ON_CALL(vision, latest()).WillByDefault([this, reading]() mutable {
      reading.sample.captureTime = clock.now();
      ++reading.sample.sequence;
      return reading;
    });
  }
  Devices devices() { return {haptic, gripper, camera, vision, clock}; }
  void ticks(FirmwareLoop& loop, int n) {
    for (int k = 0; k < n; ++k) {
      loop.tick();
      clock.advance(config.controller.period);
    }
  }
};

TEST_F(MockedTick, GivenHealthyDevicesThenEveryTickWritesFiniteCommandsToEveryDevice) {
  FirmwareLoop loop(config, devices(), nullptr);
  EXPECT_CALL(gripper, enable()).Times(1);
  EXPECT_CALL(camera, enable()).Times(1);
  EXPECT_CALL(gripper, writePositionTargets(Truly([](const JointVector& q) { return q.allFinite(); }))).Times(100);
  EXPECT_CALL(camera, writePositionTargets(_)).Times(100);
  EXPECT_CALL(haptic, write(Truly([](const hal::HapticCommand& c) { return c.force.allFinite(); }))).Times(100);
  EXPECT_CALL(gripper, quickStop()).Times(0);
  loop.start();
  ticks(loop, 100);
  EXPECT_EQ(loop.safety().activeFault(), FaultCode::kNone);
}

/// Found on the bench (docs/bench.md): CAN drives answer the first SYNC, so on the first
/// ticks their positions are the driver's placeholders (zeros, link lost) while a vision
/// sample is already there. GIVEN that WHEN the drives then report THEN the object estimate
/// and the trajectory are not built from the placeholders: with the hand at rest the
/// gripper's commands stay where the arm stands (tolerated: 1e-3 rad, the corrector's own
/// small motion; a trajectory from FK(0) moves it by tenths of a radian).
TEST_F(MockedTick, GivenDrivesNotYetReportingThenVisionIsNotCombinedWithTheirPlaceholders) {
  hal::JointDriveState placeholder;
  placeholder.status.fill(hal::DriveStatus::kLinkLost);
  int calls = 0;
  ON_CALL(gripper, read()).WillByDefault([&] { return calls++ < 5 ? placeholder : enabledAt(config.sim.gripperQ0); });
  ON_CALL(camera, read()).WillByDefault([&] { return calls < 5 ? placeholder : enabledAt(config.sim.cameraQ0); });
  JointVector last = JointVector::Zero();
  ON_CALL(gripper, writePositionTargets(_)).WillByDefault([&](const JointVector& q) {
    last = q;
    return hal::DriveResult::kOk;
  });
  FirmwareLoop loop(config, devices(), nullptr);
  loop.start();
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    ticks(loop, 1);
    if (k > 10) worst = std::max(worst, (last - config.sim.gripperQ0).cwiseAbs().maxCoeff());
    // The reservoir holds E(0) before the first valid measurement too (the bench's first rows
    // read 0 while the CAN drives had not reported yet).
    if (k < 5) {
      EXPECT_EQ(loop.lastRecord().tank, config.controller.pspm.E_0) << "tick " << k;
    }
  }
  EXPECT_LT(worst, 1e-3);
}

TEST_F(MockedTick, GivenADriveFaultWhenTheTickReadsItThenBothArmsQuickStopOnce) {
  FirmwareLoop loop(config, devices(), nullptr);
  loop.start();
  ticks(loop, 50);
  hal::JointDriveState faulted = enabledAt(config.sim.gripperQ0);
  faulted.status[2] = hal::DriveStatus::kFault;
  EXPECT_CALL(gripper, read()).WillRepeatedly(Return(faulted));
  EXPECT_CALL(gripper, quickStop()).Times(1);
  EXPECT_CALL(camera, quickStop()).Times(1);
  ticks(loop, 20);
  EXPECT_EQ(loop.safety().state(), SafetyState::kSafeStop);
}

TEST_F(MockedTick, GivenNanFromTheDeviceThenNoNanIsEverWritten) {
  FirmwareLoop loop(config, devices(), nullptr);
  loop.start();
  ticks(loop, 50);
  hapticState.position[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_CALL(haptic, write(Truly([](const hal::HapticCommand& c) { return c.force.allFinite(); })))
      .Times(AnyNumber());
  EXPECT_CALL(haptic, write(Truly([](const hal::HapticCommand& c) { return !c.force.allFinite(); }))).Times(0);
  EXPECT_CALL(gripper, writePositionTargets(Truly([](const JointVector& q) { return !q.allFinite(); }))).Times(0);
  EXPECT_CALL(gripper, writePositionTargets(Truly([](const JointVector& q) { return q.allFinite(); })))
      .Times(AnyNumber());
  ticks(loop, 50);
  EXPECT_EQ(loop.safety().activeFault(), FaultCode::kNonFiniteInput);
}

TEST_F(MockedTick, GivenTheDeadmanReleasedThenTheForceIsZero) {
  FirmwareLoop loop(config, devices(), nullptr);
  loop.start();
  ticks(loop, 50);
  hapticState.buttons.deadman = false;
  EXPECT_CALL(haptic, write(Truly([](const hal::HapticCommand& c) { return c.force.isZero(0.0); }))).Times(10);
  ticks(loop, 10);
  EXPECT_EQ(loop.safety().activeFault(), FaultCode::kDeadmanReleased);
}

TEST_F(MockedTick, GivenAVisionSampleStampedInTheFutureThenItIsRejectedAndVisionIsLostOnTime) {
  // The review's probe: one pose stamped 1e6 s ahead, then silence. Its age must not stay
  // negative for ever: it is refused, and without a valid pose vision is lost on time.
  bool first = true;
  ON_CALL(vision, latest()).WillByDefault([this, &first]() {
    hal::VisionReading r;
    r.status = first ? hal::VisionReadStatus::kNewSample : hal::VisionReadStatus::kNoNewSample;
    r.sample.cToQuality = r.sample.cTgQuality = hal::PoseQuality::kOk;
    r.sample.cTo.p = Vec3(0.0, 0.2, 0.9);
    r.sample.cTg.p = Vec3(0.1, -0.2, 0.8);
    r.sample.captureTime = clock.now() + 1e6;
    r.sample.sequence = 1;
    first = false;
    return r;
  });
  FirmwareLoop loop(config, devices(), nullptr);
  loop.start();
  ticks(loop, 1);
  EXPECT_EQ(loop.safety().activeFault(), FaultCode::kVisionBadTimestamp);
  ticks(loop, 450);
  EXPECT_EQ(loop.safety().state(), SafetyState::kNormal);
  ticks(loop, 100);  // vision_stop_ms = 500 from start-up: no valid pose ever arrived
  EXPECT_EQ(loop.safety().state(), SafetyState::kSafeStop);
  EXPECT_EQ(loop.safety().latchedCause(), FaultCode::kVisionLost);
  EXPECT_TRUE(loop.safety().everRaised(FaultCode::kVisionBadTimestamp));
}

TEST_F(MockedTick, GivenAFailingWriteThenItIsAFaultAndAPersistentOneAStop) {
  FirmwareLoop loop(config, devices(), nullptr);
  loop.start();
  ticks(loop, 50);
  ASSERT_EQ(loop.safety().state(), SafetyState::kNormal);
  ON_CALL(gripper, writePositionTargets(_)).WillByDefault(Return(hal::DriveResult::kIoError));
  ticks(loop, 2);
  EXPECT_EQ(loop.safety().activeFault(), FaultCode::kWriteFailed);
  EXPECT_EQ(loop.safety().state(), SafetyState::kNormal);
  ticks(loop, config.safety.writeFailureLimit);
  EXPECT_EQ(loop.safety().state(), SafetyState::kSafeStop);
  EXPECT_EQ(loop.safety().latchedCause(), FaultCode::kWriteFailed);
  EXPECT_GE(loop.writeFailures(), static_cast<std::uint64_t>(config.safety.writeFailureLimit));
}

TEST_F(MockedTick, GivenAShutdownThenBothArmsAreAskedToQuickStopThenToDisableAndTheForceIsOff) {
  FirmwareLoop loop(config, devices(), nullptr);
  loop.start();
  ticks(loop, 20);
  hal::JointDriveState stopped = enabledAt(config.sim.gripperQ0);
  stopped.status.fill(hal::DriveStatus::kQuickStop);
  hal::JointDriveState disabled = stopped;
  disabled.status.fill(hal::DriveStatus::kDisabled);
  {
    ::testing::InSequence order;
    EXPECT_CALL(gripper, quickStop()).Times(1);
    EXPECT_CALL(gripper, disable()).Times(1);
  }
  EXPECT_CALL(camera, quickStop()).Times(1);
  EXPECT_CALL(camera, disable()).Times(1);
  EXPECT_CALL(haptic, write(Truly([](const hal::HapticCommand& c) { return !c.forcesEnabled && c.force.isZero(); })))
      .Times(::testing::AtLeast(2));
  loop.requestShutdown();
  ticks(loop, 1);  // quick stop asked
  ON_CALL(gripper, read()).WillByDefault(Return(stopped));
  ON_CALL(camera, read()).WillByDefault(Return(stopped));
  ticks(loop, 1);  // acknowledged: disable asked
  ON_CALL(gripper, read()).WillByDefault(Return(disabled));
  ON_CALL(camera, read()).WillByDefault(Return(disabled));
  ticks(loop, 1);
  EXPECT_TRUE(loop.shutdownComplete());
}

/// Issue #14: the tick's stages run the output guard after the hold. GIVEN arms that stand
/// away from their last targets by far more than one tick's step (0.05 rad against 1 mrad)
/// WHEN a drive fault latches a stop and the loop holds both arms where they stand THEN the
/// held targets (the measured joints) are written as they are, and the fault log holds the
/// stop's cause and no output_rejected, through the quick stop and the hold that follows.
TEST_F(MockedTick, GivenALatchedStopWhenTheArmsAreHeldWhereTheyStandThenTheFaultLogHasNoOutputRejected) {
  FirmwareLoop loop(config, devices(), nullptr);
  loop.start();
  ticks(loop, 50);
  ASSERT_EQ(loop.safety().state(), SafetyState::kNormal);
  ASSERT_EQ(loop.safety().faultCount(), 0);
  JointVector offset = JointVector::Zero();
  offset[0] = 0.05;
  offset[3] = -0.05;
  hal::JointDriveState gripperFaulted = enabledAt(config.sim.gripperQ0 + offset);
  gripperFaulted.status[2] = hal::DriveStatus::kFault;
  hal::JointDriveState cameraAway = enabledAt(config.sim.cameraQ0 - offset);
  ON_CALL(gripper, read()).WillByDefault(Return(gripperFaulted));
  ON_CALL(camera, read()).WillByDefault(Return(cameraAway));
  JointVector lastGripper = JointVector::Constant(1e9);
  JointVector lastCamera = JointVector::Constant(1e9);
  ON_CALL(gripper, writePositionTargets(_)).WillByDefault([&](const JointVector& q) {
    lastGripper = q;
    return hal::DriveResult::kOk;
  });
  ON_CALL(camera, writePositionTargets(_)).WillByDefault([&](const JointVector& q) {
    lastCamera = q;
    return hal::DriveResult::kOk;
  });
  ticks(loop, 1);
  ASSERT_EQ(loop.safety().state(), SafetyState::kSafeStop);
  EXPECT_EQ(loop.safety().latchedCause(), FaultCode::kDriveFault);
  EXPECT_EQ(lastGripper, config.sim.gripperQ0 + offset) << "held where it stands, not stepped towards it";
  EXPECT_EQ(lastCamera, config.sim.cameraQ0 - offset);
  // The drives acknowledge the quick stop and hold; the loop goes on holding.
  hal::JointDriveState gripperHeld = gripperFaulted;
  gripperHeld.status.fill(hal::DriveStatus::kQuickStop);
  gripperHeld.status[2] = hal::DriveStatus::kFault;
  hal::JointDriveState cameraHeld = cameraAway;
  cameraHeld.status.fill(hal::DriveStatus::kQuickStop);
  ON_CALL(gripper, read()).WillByDefault(Return(gripperHeld));
  ON_CALL(camera, read()).WillByDefault(Return(cameraHeld));
  ticks(loop, 200);
  EXPECT_EQ(loop.safety().state(), SafetyState::kSafeStop);
  EXPECT_EQ(lastGripper, config.sim.gripperQ0 + offset);
  EXPECT_TRUE(loop.safety().everRaised(FaultCode::kDriveFault));
  EXPECT_FALSE(loop.safety().everRaised(FaultCode::kOutputRejected));
  for (int i = 0; i < loop.safety().faultCount(); ++i) {
    EXPECT_NE(loop.safety().fault(i).code, FaultCode::kOutputRejected) << "log entry " << i;
  }
}

}  // namespace
}  // namespace isc
