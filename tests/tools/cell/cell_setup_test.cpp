// isc-cell's device ends from the cell config (tools/cell/cell_setup): every peer's far
// end, addresses and ports swapped; the scenario's state, hand and faults.
#include <gtest/gtest.h>

#include <string>

#include "firmware/config/config_error.hpp"
#include "tools/cell/cell_setup.hpp"

namespace isc {
namespace {

SystemConfig benchConfig() { return loadSystemConfig(std::string(ISC_SOURCE_DIR) + "/config/bench/cell.toml"); }

TEST(CellSetup, EveryPeerIsPlayedFromItsFarEnd) {
  const SystemConfig c = benchConfig();
  const sim::BenchCellConfig b = benchCellConfig(c, nullptr);
  EXPECT_EQ(b.haptic.localPort, c.hardware.haptic.peerPort);
  EXPECT_EQ(b.haptic.peerPort, c.hardware.haptic.localPort);
  EXPECT_EQ(b.haptic.localAddress, c.hardware.haptic.peerAddress);
  ASSERT_EQ(b.gripperArm.bus, sim::BenchArmConfig::Bus::kCia402);
  EXPECT_FALSE(b.gripperArm.socketCan);
  EXPECT_EQ(b.gripperArm.canUdp.localPort, c.hardware.gripperArm.canUdp.peerPort);
  EXPECT_EQ(b.gripperArm.canUdp.peerPort, c.hardware.gripperArm.canUdp.localPort);
  EXPECT_EQ(b.gripperArm.nodeIds[5], c.hardware.gripperArm.nodeIds[5]);
  ASSERT_EQ(b.cameraArm.bus, sim::BenchArmConfig::Bus::kJointUdp);
  EXPECT_EQ(b.cameraArm.jointUdp.localPort, c.hardware.cameraArm.udp.peerPort);
  EXPECT_EQ(b.cameraArm.jointUdp.peerPort, c.hardware.cameraArm.udp.localPort);
  EXPECT_EQ(b.visionShm, c.hardware.visionShm);
}

TEST(CellSetup, TheScenarioGivesStateHandAndDeviceEndFaults) {
  const SystemConfig c = benchConfig();
  const Scenario s = parseScenario(R"(
duration_s = 5.0
[object]
position_m = [0.5, 0.1, 0.2]
rpy_rad = [0.0, 0.0, 0.0]
[[hand]]
from_s = 1.0
to_s = 2.0
lambda = [0.1, 0.0, 0.0]
[[fault]]
at_s = 1.0
duration_s = 0.5
kind = "datagram_loss"
loss = 0.25
[[fault]]
at_s = 2.0
duration_s = 0.3
kind = "loop_stall"
)",
                                   "s.toml", std::string(ISC_SOURCE_DIR) + "/config");
  const sim::BenchCellConfig b = benchCellConfig(c, &s);
  EXPECT_DOUBLE_EQ(b.cell.baseToObject.p.x(), 0.5);
  ASSERT_EQ(b.hand.size(), 1u);
  ASSERT_EQ(b.faults.size(), 1u);  // loop_stall is run-bench's (SIGSTOP of the firmware)
  EXPECT_EQ(b.faults[0].kind, sim::BenchFaultKind::kDatagramLoss);
  EXPECT_DOUBLE_EQ(b.faults[0].loss, 0.25);
}

TEST(CellSetup, TheHapticLinksDelayAndLossAreAppliedOnTheWire) {
  const SystemConfig c = benchConfig();
  const Scenario s = parseScenario("duration_s = 1.0\n[[fault]]\nat_s = 0.5\nduration_s = 0.1\n"
                                   "kind = \"haptic_delay\"\ndelay_ms = 30.0\ndelay_up_ms = 40.0\njitter_ms = 2.0\n"
                                   "[[fault]]\nat_s = 0.6\nduration_s = 0.1\nkind = \"haptic_loss\"\nloss = 0.5\nseed = 7\n",
                                   "d.toml", ".");
  const sim::BenchCellConfig b = benchCellConfig(c, &s);
  ASSERT_EQ(b.faults.size(), 2u);
  EXPECT_EQ(b.faults[0].kind, sim::BenchFaultKind::kHapticDelay);
  EXPECT_DOUBLE_EQ(b.faults[0].delayDown, 0.030);
  EXPECT_DOUBLE_EQ(b.faults[0].delayUp, 0.040);
  EXPECT_DOUBLE_EQ(b.faults[0].jitter, 0.002);
  EXPECT_EQ(b.faults[1].kind, sim::BenchFaultKind::kHapticLoss);
  EXPECT_DOUBLE_EQ(b.faults[1].loss, 0.5);
  EXPECT_EQ(b.faults[1].seed, 7u);
}

TEST(CellSetup, WhatTheCellCannotPlayIsNamed) {
  SystemConfig c = benchConfig();
  c.hal = "sim";
  EXPECT_THROW(benchCellConfig(c, nullptr), ConfigError);
}

}  // namespace
}  // namespace isc
