// Stopping reaches the drives: the firmware's own loop on the real drivers — CiA 402 over
// the in-process CAN bus with simulated nodes for the gripper arm, the joint interface over
// UDP (loopback) to its drive simulator for the camera arm — and what the drives themselves
// go through, tick by tick, when the firmware shuts down or latches a stop
// (docs/safety.md, "Stopping"). Stated time: every drive acknowledges the quick stop and
// then the disable within 20 ticks (20 ms) of the request.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

#include "drivers/can/cia402_bus.hpp"
#include "drivers/sim/inprocess_can_transport.hpp"
#include "drivers/joint_udp/joint_udp_drives.hpp"
#include "drivers/sim/joint_udp_drive_simulator.hpp"
#include "firmware/loop/firmware_loop.hpp"
#include "drivers/sim/sim_haptic_device.hpp"
#include "drivers/sim/sim_vision_pose_source.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "tests/support/udp_proxy.hpp"

namespace isc {
namespace {

constexpr double kDt = 0.001;
constexpr double kCountsPerRad = 100000.0;
constexpr int kStatedTicks = 20;

using drivers::cia402::State;

struct Bench {
  Bench() : transport(nodeParams()), bus(busConfig(), transport, clock) {
    config = defaultSystemConfig();
    config.telemetry.enabled = false;
    drivers::UdpLinkConfig pc;
    pc.peerPort = proxy.driverFacingPort();
    pc.linkTimeout = 0.05;
    cameraDrives = std::make_unique<drivers::JointUdpDrives>(pc, clock);
    drivers::UdpLinkConfig dev;
    dev.peerPort = proxy.deviceFacingPort();
    dev.linkTimeout = 0.05;
    cameraSim = std::make_unique<sim::JointUdpDriveSimulator>(dev, clock, sim::SimJointDrivesParams{0.01, 2.0},
                                                                  config.sim.cameraQ0);
    proxy.connect(cameraSim->localPort(), cameraDrives->localPort());
    hal::HapticState h;
    h.status = hal::HapticLinkStatus::kOk;
    h.buttons.deadman = true;
    h.roundTripDelay = 0.001;
    haptic.setState(h);
    EXPECT_EQ(bus.start(), hal::DriveResult::kOk);
    loop = std::make_unique<FirmwareLoop>(config, Devices{haptic, bus, *cameraDrives, vision, clock}, nullptr);
    loop->start();
  }

  static drivers::Cia402BusConfig busConfig() {
    drivers::Cia402BusConfig c;
    for (auto& s : c.scaling) s = {kCountsPerRad, 0, 1};
    c.heartbeatTimeout = 0.05;
    c.cyclePeriod = kDt;
    return c;
  }
  static std::array<sim::Cia402SimNodeParams, 6> nodeParams() {
    const JointVector q0 = defaultSystemConfig().sim.gripperQ0;
    std::array<sim::Cia402SimNodeParams, 6> p{};
    for (std::size_t j = 0; j < 6; ++j) {
      p[j].nodeId = static_cast<std::uint8_t>(j + 1);
      p[j].heartbeatPeriod = 0.01;
      p[j].initialPosition = static_cast<std::int32_t>(q0[static_cast<Eigen::Index>(j)] * kCountsPerRad);
    }
    return p;
  }

  /// One 1 kHz cycle of the whole bench: the firmware's tick, then every device's.
  void tick() {
    hal::VisionSample v;  // the camera keeps seeing the object and the gripper
    v.cTo.p = Vec3(0.0, 0.0, 0.6);
    v.cTg.p = Vec3(-0.05, 0.03, 0.45);
    v.cToQuality = v.cTgQuality = hal::PoseQuality::kOk;
    v.captureTime = clock.now();
    v.sequence = ++visionSequence;
    vision.publish(v);
    loop->tick();
    transport.advance(kDt);
    proxy.pump();
    cameraSim->step(kDt);
    proxy.pump(1);
    clock.advance(kDt);
    ++ticks;
    for (std::size_t j = 0; j < 6; ++j) {
      const State s = transport.node(j).state();
      if (canStates[j].empty() || canStates[j].back().first != s) canStates[j].push_back({s, ticks});
      const hal::DriveStatus u = cameraSim->drives().read().status[j];
      if (udpStates[j].empty() || udpStates[j].back().first != u) udpStates[j].push_back({u, ticks});
    }
  }

  bool everyDriveEnabled() {
    for (std::size_t j = 0; j < 6; ++j) {
      if (transport.node(j).state() != State::kOperationEnabled) return false;
      if (cameraSim->drives().read().status[j] != hal::DriveStatus::kEnabled) return false;
    }
    return true;
  }

  /// The states a drive went through from tick `from` on, with the tick each began.
  template <typename S>
  static std::vector<std::pair<S, int>> since(const std::vector<std::pair<S, int>>& history, int from) {
    std::vector<std::pair<S, int>> out;
    for (const auto& e : history) {
      if (e.second >= from) out.push_back(e);
    }
    return out;
  }

  SystemConfig config;
  sim::SimulatedClock clock{10.0};
  sim::InProcessCanTransport transport;
  drivers::Cia402Bus bus;
  test::UdpProxy proxy;
  std::unique_ptr<drivers::JointUdpDrives> cameraDrives;
  std::unique_ptr<sim::JointUdpDriveSimulator> cameraSim;
  sim::SimHapticDevice haptic;
  sim::SimVisionPoseSource vision;
  std::uint64_t visionSequence = 0;
  std::unique_ptr<FirmwareLoop> loop;
  int ticks = 0;
  std::array<std::vector<std::pair<State, int>>, 6> canStates;
  std::array<std::vector<std::pair<hal::DriveStatus, int>>, 6> udpStates;
};

TEST(StopAtTheDrives, GivenRunningDrivesWhenTheFirmwareShutsDownThenEveryDriveQuickStopsThenDisables) {
  Bench b;
  for (int k = 0; k < 400 && !b.everyDriveEnabled(); ++k) b.tick();
  ASSERT_TRUE(b.everyDriveEnabled()) << "the drives never came up";
  for (int k = 0; k < 50; ++k) b.tick();
  ASSERT_TRUE(b.everyDriveEnabled()) << "fault " << faultName(b.loop->safety().activeFault());
  const int requested = b.ticks;
  b.loop->requestShutdown();
  for (int k = 0; k < 200 && !b.loop->shutdownComplete(); ++k) b.tick();
  ASSERT_TRUE(b.loop->shutdownComplete());
  EXPECT_LE(b.ticks - requested, 2 * kStatedTicks);
  for (std::size_t j = 0; j < 6; ++j) {
    const auto can = Bench::since(b.canStates[j], requested + 1);
    ASSERT_EQ(can.size(), 2u) << "CiA 402 node " << j + 1;
    EXPECT_EQ(can[0].first, State::kQuickStopActive) << "node " << j + 1;
    EXPECT_EQ(can[1].first, State::kSwitchOnDisabled) << "node " << j + 1;
    EXPECT_LE(can[0].second - requested, kStatedTicks);
    EXPECT_LE(can[1].second - requested, kStatedTicks);
    const auto udp = Bench::since(b.udpStates[j], requested + 1);
    ASSERT_EQ(udp.size(), 2u) << "UDP drive " << j + 1;
    EXPECT_EQ(udp[0].first, hal::DriveStatus::kQuickStop);
    EXPECT_EQ(udp[1].first, hal::DriveStatus::kDisabled);
    EXPECT_LE(udp[1].second - requested, kStatedTicks);
  }
  EXPECT_FALSE(b.haptic.lastCommand().forcesEnabled);
  EXPECT_EQ(b.haptic.lastCommand().force, MasterVector::Zero());
  EXPECT_EQ(b.loop->writeFailures(), 0u);
}

TEST(StopAtTheDrives, GivenADriveFaultThenEveryDriveQuickStopsAndHoldsUntilTheResetGesture) {
  Bench b;
  for (int k = 0; k < 400 && !b.everyDriveEnabled(); ++k) b.tick();
  ASSERT_TRUE(b.everyDriveEnabled());
  const int injected = b.ticks;
  b.transport.injectFault(2, 0x2310);  // over-current on the gripper arm's joint 3: EMCY, fault
  for (int k = 0; k < 40; ++k) b.tick();
  EXPECT_EQ(b.loop->safety().latchedCause(), FaultCode::kDriveFault);
  for (std::size_t j = 0; j < 6; ++j) {
    const State expected = j == 2 ? State::kFault : State::kQuickStopActive;
    EXPECT_EQ(b.transport.node(j).state(), expected) << "node " << j + 1;
    EXPECT_EQ(b.cameraSim->drives().read().status[j], hal::DriveStatus::kQuickStop) << "UDP drive " << j + 1;
    if (j != 2) {
      const auto can = Bench::since(b.canStates[j], injected + 1);
      ASSERT_FALSE(can.empty());
      EXPECT_LE(can[0].second - injected, kStatedTicks);
    }
  }
  // The reset gesture: deadman released, pressed again. The fault is reset, every drive enabled.
  hal::HapticState h = b.haptic.state();
  h.buttons.deadman = false;
  b.haptic.setState(h);
  for (int k = 0; k < 5; ++k) b.tick();
  h.buttons.deadman = true;
  b.haptic.setState(h);
  for (int k = 0; k < 300 && b.loop->safety().state() != SafetyState::kNormal; ++k) b.tick();
  EXPECT_EQ(b.loop->safety().state(), SafetyState::kNormal);
  EXPECT_TRUE(b.everyDriveEnabled());
}

/// Issue #14: the joint-UDP drive link's delay is supervised, as the haptic link's is. GIVEN
/// the bench running, the camera arm's bridge answering within a tick (no drive_delay) WHEN
/// its state datagrams are then held on the wire for 15 ms (within the 50 ms link timeout:
/// the link stays up) THEN the round trip measured from the bridge's echo of the firmware's
/// send times crosses max_drive_round_trip_ms (10) and the arms stop (drive_delay, latched):
/// every drive quick-stops within the stated time.
TEST(StopAtTheDrives, GivenTheJointUdpLinksRoundTripBeyondItsBoundThenTheArmsStopWithDriveDelay) {
  Bench b;
  ASSERT_DOUBLE_EQ(b.config.safety.maxDriveRoundTrip, 0.01);
  for (int k = 0; k < 400 && !b.everyDriveEnabled(); ++k) b.tick();
  ASSERT_TRUE(b.everyDriveEnabled());
  for (int k = 0; k < 100; ++k) b.tick();
  ASSERT_EQ(b.loop->safety().state(), SafetyState::kNormal) << faultName(b.loop->safety().latchedCause());
  ASSERT_FALSE(b.loop->safety().everRaised(FaultCode::kDriveDelay));
  using A = test::UdpProxy::Action;
  b.proxy.script({A::kHold, A::kHold, A::kHold, A::kHold, A::kHold, A::kHold, A::kHold, A::kHold, A::kHold, A::kHold,
                  A::kHold, A::kHold, A::kHold, A::kHold, A::kHold});
  for (int k = 0; k < 15; ++k) b.tick();
  EXPECT_EQ(b.loop->safety().state(), SafetyState::kNormal) << "15 ms of silence is not a link loss";
  b.proxy.releaseHeld();  // the late states arrive, the oldest echoing a send time 15 ms old
  const int late = b.ticks;
  b.tick();
  EXPECT_EQ(b.loop->safety().state(), SafetyState::kSafeStop);
  EXPECT_EQ(b.loop->safety().latchedCause(), FaultCode::kDriveDelay);
  EXPECT_FALSE(b.loop->safety().everRaised(FaultCode::kDriveLinkLost));
  for (int k = 0; k < kStatedTicks; ++k) b.tick();
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_EQ(b.cameraSim->drives().read().status[j], hal::DriveStatus::kQuickStop) << "UDP drive " << j + 1;
    EXPECT_EQ(b.transport.node(j).state(), State::kQuickStopActive) << "node " << j + 1;
    const auto udp = Bench::since(b.udpStates[j], late + 1);
    ASSERT_FALSE(udp.empty());
    EXPECT_LE(udp[0].second - late, kStatedTicks);
  }
}

}  // namespace
}  // namespace isc
