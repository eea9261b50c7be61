// isc-cell's events are dated when they are seen. A wake-up can be stopped (SIGSTOP, a
// CPU-quota pause) after it read its time and before it reads its wires: what the wires
// bring in after the resumption must not be dated before it, or a test looking for the
// drives' reaction after a fault misses it (Bench.Fault.cellstop once did).
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "drivers/joint_udp/joint_udp_drives.hpp"
#include "drivers/sim/bench_cell.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "firmware/config/config_error.hpp"
#include "tools/cell/cell_setup.hpp"

namespace isc {
namespace {

/// A loopback UDP port free a moment ago (bound to 0, read, released): the two ends of the
/// link below must know each other's port before either opens.
std::uint16_t freePort() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    ADD_FAILURE() << "no free loopback port";
  }
  if (fd >= 0) ::close(fd);
  return ntohs(a.sin_port);
}

TEST(BenchCellEvents, AStateChangeSeenAfterAStopIsDatedWhenSeenNotWhenTheWakeUpBegan) {
  const SystemConfig system = loadSystemConfig(std::string(ISC_SOURCE_DIR) + "/config/bench/cell.toml");
  sim::BenchCellConfig b = benchCellConfig(system, nullptr);
  char dir[] = "/tmp/isc_bench_cell_events_XXXXXX";
  ASSERT_NE(::mkdtemp(dir), nullptr);
  b.outDir = dir;
  b.visionShm = "/isc_vision_bench_cell_events_" + std::to_string(::getpid());
  b.visionGroup.clear();  // the test user's own
  // Nothing else of the bench listens: every socket on a free port, the camera arm's
  // joint UDP link between the cell's bridge and a host end of our own.
  b.haptic.localPort = 0;
  b.gripperArm.canUdp.localPort = 0;
  ASSERT_EQ(b.cameraArm.bus, sim::BenchArmConfig::Bus::kJointUdp);
  const std::uint16_t bridgePort = freePort();
  const std::uint16_t hostPort = freePort();
  b.cameraArm.jointUdp.localPort = bridgePort;
  b.cameraArm.jointUdp.peerPort = hostPort;
  drivers::UdpLinkConfig host = b.cameraArm.jointUdp;
  host.localAddress = b.cameraArm.jointUdp.peerAddress;
  host.peerAddress = b.cameraArm.jointUdp.localAddress;
  host.localPort = hostPort;
  host.peerPort = bridgePort;

  const double start = 100.0;
  sim::SimulatedClock clock(start);
  {
    sim::BenchCell cell(b, clock, start);
    drivers::JointUdpDrives pc(host, clock);
    ASSERT_EQ(pc.enable(), hal::DriveResult::kOk);
    ASSERT_EQ(pc.writePositionTargets(JointVector::Zero()), hal::DriveResult::kOk);
    // The wake-up read t = 1 s, then the process stood still for 2 s: the enable it reads
    // now arrived during the stop.
    clock.set(start + 3.0);
    ASSERT_TRUE(cell.tick(1.0, 1)) << cell.error();
    ASSERT_TRUE(cell.flush()) << cell.error();
  }
  ::shm_unlink(b.visionShm.c_str());

  std::ifstream events(std::string(dir) + "/cell_events.jsonl");
  std::string line;
  bool seen = false;
  while (std::getline(events, line)) {
    const nlohmann::json e = nlohmann::json::parse(line);
    if (e["device"] == "camera_arm.joint1" && e["event"] == "operation_enabled") {
      seen = true;
      EXPECT_GE(e["t"].get<double>(), 3.0) << line;
    }
  }
  EXPECT_TRUE(seen) << "the bridge's drives were not enabled by the host's command";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace isc
