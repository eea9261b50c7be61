// Real-time set-up: what config asked for and the system refused is an error on the cell
// (hal = "hardware" without allow_refused) and a warning elsewhere. The refusal is made real
// by dropping to an unprivileged user in a child process (root cannot be refused SCHED_FIFO).
#include "firmware/runtime/realtime.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace isc {
namespace {

/// Runs `body` in a child that gave up root and real-time limits; returns its exit status.
template <typename Body>
int asUnprivileged(Body body) {
  const pid_t child = fork();
  if (child == 0) {
    const rlimit none{0, 0};
    setrlimit(RLIMIT_RTPRIO, &none);
    setrlimit(RLIMIT_MEMLOCK, &none);
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(90);
    _exit(body());
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100 + WTERMSIG(status);
}

TEST(Realtime, ARefusalIsAnErrorOnTheCellAndAWarningElsewhere) {
  RealtimeConfig config;
  config.enabled = true;
  config.priority = 80;
  EXPECT_EQ(asUnprivileged([&] {
              try {
                enterRealtime(config, true);
                return 1;  // accepted a loop without SCHED_FIFO
              } catch (const std::runtime_error& e) {
                const std::string what = e.what();
                const bool named = what.find("mlockall") != std::string::npos ||
                                   what.find("SCHED_FIFO") != std::string::npos;
                return named && what.find("allow_refused") != std::string::npos ? 0 : 2;
              }
            }),
            0);
  EXPECT_EQ(asUnprivileged([&] {
              try {
                const auto warnings = enterRealtime(config, false);
                for (const std::string& w : warnings) {
                  if (w.find("SCHED_FIFO priority 80 refused") != std::string::npos) return 0;
                }
                return 3;
              } catch (...) {
                return 4;
              }
            }),
            0);
}

TEST(Realtime, TheKernelCheckSaysPlainlyWhenItIsNotPreemptRt) {
  RealtimeConfig config;
  for (const RealtimeCheck& c : checkRealtimeEnvironment(config)) {
    if (c.item != "PREEMPT_RT kernel") continue;
    if (!c.ok) {
      EXPECT_EQ(c.detail.rfind("missing: this kernel is ", 0), 0u) << c.detail;
    }
    return;
  }
  FAIL() << "no kernel check";
}

}  // namespace
}  // namespace isc
