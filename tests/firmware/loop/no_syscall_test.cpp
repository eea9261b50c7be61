// The tick makes no system call of its own: with the simulated devices (which make none
// either), a child process in seccomp strict mode — where any system call but read,
// write, exit and sigreturn kills it — runs thousands of ticks and exits normally.
#include <gtest/gtest.h>
#include <linux/seccomp.h>
#include <sys/prctl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include "drivers/sim/sine_hand.hpp"
#include "firmware/simulated_loop.hpp"

namespace isc {
namespace {

TEST(TickSystemCalls, GivenSimulatedDevicesTheTickMakesNoSystemCall) {
  SystemConfig config = defaultSystemConfig();
  const sim::SineHand hand = sim::busyHand(config.sim.deviceTravel);
  SimulatedLoop sim(config, hand, 256);
  sim.start(300);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    if (prctl(PR_SET_SECCOMP, SECCOMP_MODE_STRICT) != 0) syscall(SYS_exit, 2);
    for (int k = 0; k < 3000; ++k) sim.tick();
    syscall(SYS_exit, sim.loop().ticks() == 3300 ? 0 : 3);  // exit, not exit_group: strict mode allows only that
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "child killed by signal " << WTERMSIG(status)
                                 << ": a system call inside the tick";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace isc
