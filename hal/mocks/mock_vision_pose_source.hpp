#pragma once
#include <gmock/gmock.h>

#include "hal/vision_pose_source.hpp"

namespace isc::hal {
// The interface is noexcept; GoogleMock reports failures without throwing.
// NOLINTBEGIN(bugprone-exception-escape)
class MockVisionPoseSource : public VisionPoseSource {
 public:
  MOCK_METHOD(VisionReading, latest, (), (noexcept, override));
};
// NOLINTEND(bugprone-exception-escape)
}  // namespace isc::hal
