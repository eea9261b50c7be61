#pragma once
// The 1 kHz master clock: one tick per period on clock_nanosleep(CLOCK_MONOTONIC,
// TIMER_ABSTIME). The n-th wake-up is scheduled at start + n·T, so the period never
// drifts; dt is always T (the control law runs on the nominal period, and the measured
// wake-up latency is reported, not fed back). A tick that overruns its deadline is
// counted; the schedule then skips the missed slots — the phase is kept, no burst of
// catch-up ticks follows.
#include <atomic>
#include <cstdint>
#include <functional>

namespace isc {

struct RunnerStatistics {
  std::uint64_t ticks = 0;
  std::uint64_t deadlineMisses = 0;   ///< ticks that ended after their deadline
  std::uint64_t skippedSlots = 0;     ///< periods skipped to keep the phase
  std::int64_t maxComputeNs = 0;
  std::int64_t maxWakeupLatencyNs = 0;
  double sumComputeNs = 0.0;
};

class PeriodicRunner {
 public:
  /// tick(consecutiveMisses) returns false to stop. period in ns. Stops when `stop`
  /// becomes true (set from a signal handler) or after maxTicks (0: no limit).
  /// onTiming(wakeupLatencyNs, computeNs) is called after each tick when set.
  using Tick = std::function<bool(int consecutiveMisses)>;
  using Timing = std::function<void(std::int64_t wakeupLatencyNs, std::int64_t computeNs)>;

  PeriodicRunner(std::int64_t periodNs, const std::atomic<bool>& stop) noexcept : period_(periodNs), stop_(stop) {}

  RunnerStatistics run(const Tick& tick, std::uint64_t maxTicks, const Timing& onTiming = {});

 private:
  std::int64_t period_;
  const std::atomic<bool>& stop_;
};

}  // namespace isc
