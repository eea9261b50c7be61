// The mocks stand in for every HAL interface (the firmware's mocked-tick tests rely on them).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "hal/mocks/mock_clock.hpp"
#include "hal/mocks/mock_haptic_device.hpp"
#include "hal/mocks/mock_joint_drives.hpp"
#include "hal/mocks/mock_vision_pose_source.hpp"

namespace isc::hal {
namespace {

using ::testing::Return;

TEST(HalMocks, AreUsableThroughTheInterfaces) {
  MockClock clock;
  MockHapticDevice haptic;
  MockJointDrives drives;
  MockVisionPoseSource vision;
  EXPECT_CALL(clock, now()).WillOnce(Return(1.5));
  EXPECT_CALL(haptic, write(::testing::_)).WillOnce(Return(HapticWriteResult::kIoError));
  EXPECT_CALL(drives, enable()).WillOnce(Return(DriveResult::kOk));
  EXPECT_CALL(vision, latest()).WillOnce(Return(VisionReading{}));
  const Clock& c = clock;
  HapticDevice& h = haptic;
  JointDrives& d = drives;
  VisionPoseSource& v = vision;
  EXPECT_EQ(c.now(), 1.5);
  EXPECT_EQ(h.write({}), HapticWriteResult::kIoError);
  EXPECT_EQ(d.enable(), DriveResult::kOk);
  EXPECT_EQ(v.latest().status, VisionReadStatus::kNoSample);
}

}  // namespace
}  // namespace isc::hal
