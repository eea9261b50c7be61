// The clock the loop paces on: monotonic, and free of allocation.
#include <gtest/gtest.h>

#include "drivers/clock/monotonic_clock.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc::drivers {
namespace {

TEST(MonotonicClock, NeverGoesBackwardsAndDoesNotAllocate) {
  const MonotonicClock clock;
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

}  // namespace
}  // namespace isc::drivers
