#include "drivers/clock/monotonic_clock.hpp"

#include <time.h>

namespace isc::drivers {

double MonotonicClock::now() const noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace isc::drivers
