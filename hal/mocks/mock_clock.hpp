#pragma once
#include <gmock/gmock.h>

#include "hal/clock.hpp"

namespace isc::hal {
// The interface is noexcept; GoogleMock reports failures without throwing.
// NOLINTBEGIN(bugprone-exception-escape)
class MockClock : public Clock {
 public:
  MOCK_METHOD(double, now, (), (const, noexcept, override));
};
// NOLINTEND(bugprone-exception-escape)
}  // namespace isc::hal
