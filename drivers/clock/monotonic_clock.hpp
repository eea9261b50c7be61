#pragma once
// CLOCK_MONOTONIC in seconds. clock_gettime is served by the vDSO on Linux x86-64:
// no system call, no allocation, never blocks.
#include "hal/clock.hpp"

namespace isc::drivers {

class MonotonicClock final : public hal::Clock {
 public:
  double now() const noexcept override;
};

}  // namespace isc::drivers
