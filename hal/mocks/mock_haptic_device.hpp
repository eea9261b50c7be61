#pragma once
#include <gmock/gmock.h>

#include "hal/haptic_device.hpp"

namespace isc::hal {
// The interface is noexcept; GoogleMock reports failures without throwing.
// NOLINTBEGIN(bugprone-exception-escape)
class MockHapticDevice : public HapticDevice {
 public:
  MOCK_METHOD(HapticState, read, (), (noexcept, override));
  MOCK_METHOD(HapticWriteResult, write, (const HapticCommand& command), (noexcept, override));
};
// NOLINTEND(bugprone-exception-escape)
}  // namespace isc::hal
