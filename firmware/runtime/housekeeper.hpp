#pragma once
// The firmware's second thread, never in the 1 kHz loop: everything that must make a
// blocking or slow system call while the loop runs. It tells the service manager the
// firmware is alive (systemd's watchdog: sd_notify WATCHDOG=1, only while the loop's
// tick count advances, so a hung loop is restarted into a safe state), and runs the
// devices' maintenance (re-opening the vision segment). It shares only atomics with the
// loop: the tick count it reads, the flags and mappings the drivers hand over.
// SCHED_OTHER, off the loop's CPU.
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <thread>

namespace isc {

/// sd_notify when the process runs under systemd (NOTIFY_SOCKET set); no-ops otherwise.
namespace service {
/// The watchdog interval the service manager expects pings within (s), 0 when there is none.
double watchdogInterval() noexcept;
void ready() noexcept;                                     ///< READY=1, with a STATUS line
void stopping() noexcept;                                  ///< STOPPING=1
void status(const std::string& text) noexcept;             ///< STATUS=…
void watchdog() noexcept;                                  ///< WATCHDOG=1
}  // namespace service

class Housekeeper {
 public:
  /// Work for each round (every `period` s): device maintenance; returns a message to log, or empty.
  using Work = std::function<std::string()>;

  /// Starts the thread. `ticks` is the loop's tick count (relaxed stores by the loop).
  /// loopCpu: the loop's pinned CPU, which this thread keeps off (-1: none).
  Housekeeper(const std::atomic<std::uint64_t>& ticks, Work work, int loopCpu, double period = 0.05);
  ~Housekeeper();
  Housekeeper(const Housekeeper&) = delete;
  Housekeeper& operator=(const Housekeeper&) = delete;

  /// Watchdog pings sent so far.
  std::uint64_t pings() const noexcept { return pings_.load(std::memory_order_relaxed); }
  /// From the loop's thread when the shutdown starts: this thread tells the service manager
  /// (a notification is a system call that can block; the loop makes none).
  void shuttingDown() noexcept { shuttingDown_.store(true, std::memory_order_relaxed); }

 private:
  void run();

  const std::atomic<std::uint64_t>& ticks_;
  Work work_;
  int loopCpu_;
  double period_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> shuttingDown_{false};
  std::atomic<std::uint64_t> pings_{0};
  std::thread thread_;
};

}  // namespace isc
