#include "firmware/runtime/housekeeper.hpp"

#include <sched.h>
#include <systemd/sd-daemon.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>

namespace isc {
namespace service {

double watchdogInterval() noexcept {
  std::uint64_t usec = 0;
  return sd_watchdog_enabled(0, &usec) > 0 ? static_cast<double>(usec) * 1e-6 : 0.0;
}

void ready() noexcept { sd_notify(0, "READY=1\nSTATUS=loop running"); }
void stopping() noexcept { sd_notify(0, "STOPPING=1\nSTATUS=stopping the drives"); }
void status(const std::string& text) noexcept { sd_notify(0, ("STATUS=" + text).c_str()); }
void watchdog() noexcept { sd_notify(0, "WATCHDOG=1"); }

}  // namespace service

Housekeeper::Housekeeper(const std::atomic<std::uint64_t>& ticks, Work work, int loopCpu, double period)
    : ticks_(ticks), work_(std::move(work)), loopCpu_(loopCpu), period_(period), thread_([this] { run(); }) {}

Housekeeper::~Housekeeper() {
  stop_.store(true, std::memory_order_relaxed);
  if (thread_.joinable()) thread_.join();
}

void Housekeeper::run() {
  if (loopCpu_ >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    const long cpus = sysconf(_SC_NPROCESSORS_ONLN);
    for (long c = 0; c < cpus; ++c) {
      if (c != loopCpu_) CPU_SET(static_cast<int>(c), &set);
    }
    if (CPU_COUNT(&set) > 0) sched_setaffinity(0, sizeof set, &set);  // best effort: a 1-CPU box shares it
  }
  // Ping at half the interval the service manager expects, and only for a loop that moved.
  const double interval = service::watchdogInterval();
  const double pingEvery = interval > 0.0 ? interval / 2.0 : 0.0;
  double sincePing = 0.0;
  std::uint64_t lastTicks = ticks_.load(std::memory_order_relaxed);
  std::string lastMessage;
  const timespec nap{static_cast<time_t>(period_), static_cast<long>((period_ - static_cast<double>(static_cast<time_t>(period_))) * 1e9)};
  bool toldStopping = false;
  while (!stop_.load(std::memory_order_relaxed)) {
    nanosleep(&nap, nullptr);
    if (!toldStopping && shuttingDown_.load(std::memory_order_relaxed)) {
      service::stopping();
      toldStopping = true;
    }
    sincePing += period_;
    if (pingEvery > 0.0 && sincePing >= pingEvery) {
      const std::uint64_t now = ticks_.load(std::memory_order_relaxed);
      if (now != lastTicks) {
        service::watchdog();
        pings_.fetch_add(1, std::memory_order_relaxed);
      }
      lastTicks = now;
      sincePing = 0.0;
    }
    if (work_) {
      std::string message = work_();
      if (!message.empty() && message != lastMessage) std::fprintf(stderr, "isc-firmware: %s\n", message.c_str());
      lastMessage = std::move(message);  // a condition is reported when it appears, not every round
    }
  }
}

}  // namespace isc
