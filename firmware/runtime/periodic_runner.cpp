#include "firmware/runtime/periodic_runner.hpp"

#include <time.h>

#include <cerrno>

#include "firmware/loop/phase_timer.hpp"

namespace isc {
namespace {

timespec toTimespec(std::int64_t ns) noexcept {
  return {static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
}

}  // namespace

RunnerStatistics PeriodicRunner::run(const Tick& tick, std::uint64_t maxTicks, const Timing& onTiming) {
  RunnerStatistics stats;
  std::int64_t next = monotonicNanoseconds() + period_;
  int consecutiveMisses = 0;
  while (!stop_.load(std::memory_order_relaxed) && (maxTicks == 0 || stats.ticks < maxTicks)) {
    const timespec wake = toTimespec(next);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
      if (stop_.load(std::memory_order_relaxed)) break;
    }
    const std::int64_t woke = monotonicNanoseconds();
    const std::int64_t latency = woke - next;
    const bool keepGoing = tick(consecutiveMisses);
    const std::int64_t done = monotonicNanoseconds();
    const std::int64_t compute = done - woke;
    ++stats.ticks;
    stats.sumComputeNs += static_cast<double>(compute);
    if (compute > stats.maxComputeNs) stats.maxComputeNs = compute;
    if (latency > stats.maxWakeupLatencyNs) stats.maxWakeupLatencyNs = latency;
    if (onTiming) onTiming(latency, compute);
    const std::int64_t deadline = next + period_;
    if (done > deadline) {
      ++stats.deadlineMisses;
      ++consecutiveMisses;
      // Keep the phase: the next slot is the first one still ahead of us.
      const std::int64_t behind = (done - next) / period_;
      stats.skippedSlots += static_cast<std::uint64_t>(behind - 1 > 0 ? behind - 1 : 0);
      next += behind * period_;
    } else {
      consecutiveMisses = 0;
    }
    next += period_;
    if (!keepGoing) break;
  }
  return stats;
}

}  // namespace isc
