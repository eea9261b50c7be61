#include "firmware/runtime/realtime.hpp"

#include <pmmintrin.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <unistd.h>
#include <xmmintrin.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace isc {
namespace {

bool preemptRt(std::string& detail) {
  std::ifstream rt("/sys/kernel/realtime");
  int flag = 0;
  if (rt >> flag && flag == 1) {
    detail = "/sys/kernel/realtime = 1";
    return true;
  }
  utsname u{};
  uname(&u);
  const bool isRt = std::strstr(u.version, "PREEMPT_RT") != nullptr;
  // Say plainly which way it is: a bare "PREEMPT_DYNAMIC" version string reads like a yes.
  detail = std::string(isRt ? "" : "missing: this kernel is ") + u.release + " " + u.version;
  return isRt;
}

void prefaultStack() {
  // Touch the stack the loop may use, so its pages are resident before the first tick.
  constexpr std::size_t kStack = 512 * 1024;
  unsigned char buffer[kStack];
  for (std::size_t i = 0; i < kStack; i += 4096) buffer[i] = 0;
  buffer[kStack - 1] = 0;
  asm volatile("" : : "r"(buffer) : "memory");  // the writes must happen
}

}  // namespace

std::vector<RealtimeCheck> checkRealtimeEnvironment(const RealtimeConfig& config) {
  std::vector<RealtimeCheck> checks;
  RealtimeCheck kernel{"PREEMPT_RT kernel", false, ""};
  kernel.ok = preemptRt(kernel.detail);
  checks.push_back(kernel);
  const bool root = geteuid() == 0;
  rlimit mem{};
  getrlimit(RLIMIT_MEMLOCK, &mem);
  checks.push_back({"memlock limit", root || mem.rlim_cur == RLIM_INFINITY,
                    mem.rlim_cur == RLIM_INFINITY ? "unlimited"
                                                  : std::to_string(mem.rlim_cur / 1024) + " KiB" +
                                                        (root ? " (root: CAP_IPC_LOCK)" : " (need unlimited)")});
  rlimit prio{};
  getrlimit(RLIMIT_RTPRIO, &prio);
  checks.push_back({"rtprio limit", root || prio.rlim_cur >= static_cast<rlim_t>(config.priority),
                    std::to_string(prio.rlim_cur) + (root ? " (root: CAP_SYS_NICE)" : " (need >= priority)")});
  return checks;
}

void flushDenormals() noexcept {
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
}

std::vector<std::string> enterRealtime(const RealtimeConfig& config, bool refusalIsError) {
  std::vector<std::string> warnings;
  auto environment = [&](const std::string& what) {
    if (config.requirePreemptRt) throw std::runtime_error("real-time start-up: " + what);
    warnings.push_back(what);
  };
  // What config asked for and the system refused: on the cell an error (the loop would run
  // with page faults or at the mercy of every other task), a warning elsewhere.
  auto refused = [&](const std::string& what) {
    if (refusalIsError || config.requirePreemptRt) {
      throw std::runtime_error("real-time start-up: " + what +
                               " (run with CAP_SYS_NICE and CAP_IPC_LOCK, see docs/deploy.md, or set "
                               "[realtime] allow_refused = true to accept a degraded loop)");
    }
    warnings.push_back(what);
  };
  for (const RealtimeCheck& c : checkRealtimeEnvironment(config)) {
    if (!c.ok) environment(c.item + ": " + c.detail);
  }
  flushDenormals();
  if (!config.enabled) return warnings;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) refused(std::string("mlockall failed: ") + std::strerror(errno));
  prefaultStack();
  sched_param sp{};
  sp.sched_priority = config.priority;
  if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
    refused("SCHED_FIFO priority " + std::to_string(config.priority) + " refused: " + std::strerror(errno));
  }
  if (config.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(config.cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
      refused("affinity to CPU " + std::to_string(config.cpu) + " refused: " + std::strerror(errno));
    }
  }
  return warnings;
}

}  // namespace isc
