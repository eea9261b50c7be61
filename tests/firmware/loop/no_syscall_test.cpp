// The tick makes no system call of its own: with the simulated devices (which make none
// either), a child process in seccomp strict mode — where any system call but read,
// write, exit and sigreturn kills it — runs thousands of ticks and exits normally.
#include <gtest/gtest.h>
#include <linux/seccomp.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>

#include "firmware/loop/firmware_loop.hpp"
#include "firmware/sim_setup.hpp"

namespace isc {
namespace {

struct MovingHand : sim::HandScript {
  MasterVector target(double t) const noexcept override {
    MasterVector y;
    y << 0.02 * std::sin(t), 0.02 * std::cos(t), 0.01, 0.5;
    return y;
  }
};

TEST(TickSystemCalls, GivenSimulatedDevicesTheTickMakesNoSystemCall) {
  SystemConfig config = defaultSystemConfig();
  config.telemetry.enabled = false;
  MovingHand hand;
  sim::SimCell cell(simCellParameters(config), hand);
  std::vector<unsigned char> ring(telemetryRingBytes(256));
  TelemetryWriter telemetry(ring.data(), 256);
  FirmwareLoop loop(config, cell.devices(), &telemetry);
  loop.start();
  for (int k = 0; k < 300; ++k) {
    loop.tick();
    cell.advance(sim::SimFaults{});
  }
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (prctl(PR_SET_SECCOMP, SECCOMP_MODE_STRICT) != 0) syscall(SYS_exit, 2);
    for (int k = 0; k < 3000; ++k) {
      loop.tick();
      cell.advance(sim::SimFaults{});
    }
    syscall(SYS_exit, loop.ticks() == 3300 ? 0 : 3);  // exit, not exit_group: strict mode allows only that
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "child killed by signal " << WTERMSIG(status)
                                 << ": a system call inside the tick";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace isc
