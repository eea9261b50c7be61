#pragma once
// Real-time set-up of the loop thread, done once before the first tick: memory locked
// and the stack prefaulted (no page fault in the loop), SCHED_FIFO and CPU affinity from
// config, denormals flushed; and the start-up checks of the RT environment, which fail
// loudly in production and only warn in simulation.
#include <string>
#include <vector>

#include "firmware/config/system_config.hpp"

namespace isc {

struct RealtimeCheck {
  std::string item;
  bool ok = false;
  std::string detail;
};

/// PREEMPT_RT kernel, memlock and rtprio limits (or the capabilities that lift them).
std::vector<RealtimeCheck> checkRealtimeEnvironment(const RealtimeConfig& config);

/// Applies config (mlockall, stack prefault, SCHED_FIFO priority, affinity) to the calling
/// thread. Throws std::runtime_error naming what failed when config.requirePreemptRt (any
/// check), or when `refusalIsError` and the system refused what config asked for (the
/// cell: hal = "hardware" without [realtime] allow_refused); otherwise returns the warnings.
std::vector<std::string> enterRealtime(const RealtimeConfig& config, bool refusalIsError = false);

/// Flush-to-zero and denormals-are-zero in this thread: a denormal costs ~100 cycles per
/// operation on x86, a data-dependent slowdown the loop must not have.
void flushDenormals() noexcept;

}  // namespace isc
