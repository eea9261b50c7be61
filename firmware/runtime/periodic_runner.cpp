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

RunnerStatistics PeriodicRunner::run(const Tick& tick, const Timing& onTiming) {
  RunnerStatistics stats;
  std::int64_t next = monotonicNanoseconds() + period_;
  TickTiming timing;
  for (;;) {
    const timespec wake = toTimespec(next);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) == EINTR) {
      // A signal (SIGTERM): the tick that follows sees it and starts the shutdown.
    }
    const std::int64_t woke = monotonicNanoseconds();
    const std::int64_t latency = woke - next;
    // Periods that passed with no tick in them before this one (a stopped process, a
    // preemption longer than a period): the wake-up itself is that late.
    const std::int64_t overslept = latency / period_;
    if (overslept > 0) {
      timing.missedPeriods += static_cast<std::uint64_t>(overslept);
      stats.skippedSlots += static_cast<std::uint64_t>(overslept);
      next += overslept * period_;
    }
    const bool keepGoing = tick(timing);
    timing = TickTiming{};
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
      timing.late = true;
      timing.consecutiveMisses = lateInARow_ + 1;
      lateInARow_ = timing.consecutiveMisses;
      // Keep the phase: the next slot is the first one still ahead of us.
      const std::int64_t behind = (done - next) / period_;
      const std::int64_t skipped = behind - 1 > 0 ? behind - 1 : 0;
      stats.skippedSlots += static_cast<std::uint64_t>(skipped);
      timing.missedPeriods += static_cast<std::uint64_t>(skipped);
      next += behind * period_;
    } else {
      lateInARow_ = 0;
    }
    next += period_;
    if (!keepGoing) break;
  }
  return stats;
}

}  // namespace isc
