#pragma once
#include <gmock/gmock.h>

#include "hal/joint_drives.hpp"

namespace isc::hal {
// The interface is noexcept; GoogleMock reports failures without throwing.
// NOLINTBEGIN(bugprone-exception-escape)
class MockJointDrives : public JointDrives {
 public:
  MOCK_METHOD(JointDriveState, read, (), (noexcept, override));
  MOCK_METHOD(DriveResult, writePositionTargets, (const JointVector& target), (noexcept, override));
  MOCK_METHOD(DriveResult, enable, (), (noexcept, override));
  MOCK_METHOD(DriveResult, disable, (), (noexcept, override));
  MOCK_METHOD(DriveResult, quickStop, (), (noexcept, override));
  MOCK_METHOD(DriveResult, faultReset, (), (noexcept, override));
};
// NOLINTEND(bugprone-exception-escape)
}  // namespace isc::hal
