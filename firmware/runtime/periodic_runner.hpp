#pragma once
// The 1 kHz master clock: one tick per period on clock_nanosleep(CLOCK_MONOTONIC,
// TIMER_ABSTIME). The n-th wake-up is scheduled at start + n·T, so the period never
// drifts; dt is always T (the control law runs on the nominal period, and the measured
// wake-up latency is reported, not fed back). A tick that overruns its deadline is
// counted, and so is every period the schedule then skips to keep the phase (a stall of
// 300 ms is 300 missed periods, not one late tick): the next tick gets both, and the
// safety layer decides (docs/safety.md). No burst of catch-up ticks follows.
#include <cstdint>
#include <functional>

#include "firmware/loop/firmware_loop.hpp"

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
  /// tick(timing) returns false to stop (the caller decides: signals, duration, the end of
  /// a shutdown sequence). onTiming(wakeupLatencyNs, computeNs) is called after each tick
  /// when set. period in ns.
  using Tick = std::function<bool(const TickTiming& timing)>;
  using Timing = std::function<void(std::int64_t wakeupLatencyNs, std::int64_t computeNs)>;

  explicit PeriodicRunner(std::int64_t periodNs) noexcept : period_(periodNs) {}

  RunnerStatistics run(const Tick& tick, const Timing& onTiming = {});

 private:
  std::int64_t period_;
  int lateInARow_ = 0;
};

}  // namespace isc
