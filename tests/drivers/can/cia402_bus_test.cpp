// Cia402Bus (host) against simulated CiA 402 nodes on the in-process bus.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

#include "drivers/can/cia402_bus.hpp"
#include "drivers/sim/inprocess_can_transport.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc::drivers {
namespace {

constexpr double kDt = 0.001;
constexpr double kCountsPerRad = 100000.0;

Cia402BusConfig busConfig() {
  Cia402BusConfig c;
  c.nodeIds = {11, 12, 13, 14, 15, 16};
  for (JointScaling& s : c.scaling) s = {kCountsPerRad, 1000, 1};
  c.scaling[1].direction = -1;
  c.heartbeatTimeout = 0.03;
  c.cyclePeriod = kDt;
  return c;
}

std::array<sim::Cia402SimNodeParams, 6> nodeParams() {
  std::array<sim::Cia402SimNodeParams, 6> p{};
  for (std::size_t j = 0; j < 6; ++j) {
    p[j].nodeId = static_cast<std::uint8_t>(11 + j);
    p[j].timeConstant = 0.01;
    p[j].heartbeatPeriod = 0.01;
    p[j].initialPosition = 1000 + 5000 * static_cast<std::int32_t>(j);  // q_j = 0.05 j rad (joint 2 mirrored)
  }
  return p;
}

class Cia402BusTest : public ::testing::Test {
 protected:
  Cia402BusTest() : bus(busConfig(), transport, clock) {}

  /// One cycle: read → write (RPDOs + SYNC) → the bus time advances by kDt.
  hal::JointDriveState tick(const JointVector& target) {
    const hal::JointDriveState s = bus.read();
    EXPECT_EQ(bus.writePositionTargets(target), hal::DriveResult::kOk);
    transport.advance(kDt);
    clock.advance(kDt);
    return s;
  }
  hal::JointDriveState bringUp() {
    EXPECT_EQ(bus.start(), hal::DriveResult::kOk);
    hal::JointDriveState s;
    for (int k = 0; k < 15; ++k) s = tick(hold);
    EXPECT_EQ(bus.enable(), hal::DriveResult::kOk);
    for (int k = 0; k < 6; ++k) s = tick(hold);
    return s;
  }

  std::array<sim::Cia402SimNodeParams, 6> params = nodeParams();
  sim::InProcessCanTransport transport{params};
  sim::SimulatedClock clock{1.0};
  Cia402Bus bus;
  JointVector hold = JointVector::Zero();
};

TEST_F(Cia402BusTest, BeforeHeartbeatsEveryDriveIsLinkLost) {
  const hal::JointDriveState s = bus.read();
  for (const hal::DriveStatus d : s.status) EXPECT_EQ(d, hal::DriveStatus::kLinkLost);
}

TEST_F(Cia402BusTest, BringUpReachesOperationEnabledWithoutMoving) {
  hold = bus.read().position;  // not known yet: zeros; targets are replaced by actual until enabled
  EXPECT_EQ(bus.start(), hal::DriveResult::kOk);
  hal::JointDriveState s;
  for (int k = 0; k < 15; ++k) s = tick(hold);
  for (const hal::DriveStatus d : s.status) EXPECT_EQ(d, hal::DriveStatus::kDisabled);
  EXPECT_NEAR(s.position[3], 0.15, 1e-12);
  EXPECT_NEAR(s.position[1], -0.05, 1e-12);  // direction -1
  hold = s.position;
  EXPECT_EQ(bus.enable(), hal::DriveResult::kOk);
  for (int k = 0; k < 6; ++k) s = tick(hold);
  ASSERT_TRUE(s.allEnabled());
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_EQ(bus.driveState(j), cia402::State::kOperationEnabled);
    EXPECT_EQ(transport.node(j).position(), params[j].initialPosition);
  }
}

TEST_F(Cia402BusTest, CyclicTargetIsFollowed) {
  hold = JointVector::Zero();
  EXPECT_EQ(bus.start(), hal::DriveResult::kOk);
  for (int k = 0; k < 15; ++k) hold = tick(hold).position;
  EXPECT_EQ(bus.enable(), hal::DriveResult::kOk);
  hal::JointDriveState s;
  for (int k = 0; k < 6; ++k) s = tick(hold);
  ASSERT_TRUE(s.allEnabled());
  JointVector target;
  target << 0.2, -0.1, 0.3, 0.0, -0.25, 0.1;
  for (int k = 0; k < 200; ++k) s = tick(target);
  EXPECT_LT((s.position - target).cwiseAbs().maxCoeff(), 1e-4);
  std::int32_t counts = 0;
  ASSERT_TRUE(bus.toCounts(1, target[1], counts));
  EXPECT_EQ(transport.node(1).latchedTarget(), counts);
  EXPECT_EQ(counts, 1000 + 10000);  // -1 * -0.1 rad * 1e5 + offset
  EXPECT_NEAR(s.velocity.cwiseAbs().maxCoeff(), 0.0, 1e-3);
}

TEST_F(Cia402BusTest, EmcyReportsFaultUntilResetThenReenables) {
  hal::JointDriveState s = bringUp();
  ASSERT_TRUE(s.allEnabled());
  hold = s.position;
  transport.injectFault(2, 0x2310);  // over-current
  s = tick(hold);
  s = tick(hold);
  EXPECT_EQ(s.status[2], hal::DriveStatus::kFault);
  EXPECT_EQ(bus.lastEmcyCode(2), 0x2310);
  EXPECT_EQ(s.status[0], hal::DriveStatus::kEnabled);
  EXPECT_EQ(bus.counters().emcyReceived, 1u);
  EXPECT_EQ(bus.enable(), hal::DriveResult::kOk);  // enabling does not clear a fault
  for (int k = 0; k < 5; ++k) s = tick(hold);
  EXPECT_EQ(s.status[2], hal::DriveStatus::kFault);
  EXPECT_EQ(bus.faultReset(), hal::DriveResult::kOk);
  for (int k = 0; k < 6; ++k) s = tick(hold);
  EXPECT_EQ(s.status[2], hal::DriveStatus::kDisabled);
  EXPECT_EQ(bus.lastEmcyCode(2), 0);
  EXPECT_EQ(bus.enable(), hal::DriveResult::kOk);
  for (int k = 0; k < 6; ++k) s = tick(hold);
  EXPECT_TRUE(s.allEnabled());
}

TEST_F(Cia402BusTest, HeartbeatLossIsLinkLostThenRecovers) {
  hal::JointDriveState s = bringUp();
  ASSERT_TRUE(s.allEnabled());
  transport.node(4).setSilent(true);
  for (int k = 0; k < 25; ++k) s = tick(s.position);
  EXPECT_EQ(s.status[4], hal::DriveStatus::kEnabled);  // within the 30 ms timeout
  for (int k = 0; k < 20; ++k) s = tick(s.position);
  EXPECT_EQ(s.status[4], hal::DriveStatus::kLinkLost);
  EXPECT_EQ(s.status[3], hal::DriveStatus::kEnabled);
  EXPECT_EQ(bus.counters().heartbeatTimeouts, 1u);
  transport.node(4).setSilent(false);
  for (int k = 0; k < 15; ++k) s = tick(s.position);
  EXPECT_EQ(s.status[4], hal::DriveStatus::kEnabled);
}

TEST_F(Cia402BusTest, WithoutSyncTheStatesAgeAndTheDrivesAreLinkLost) {
  hal::JointDriveState s = bringUp();
  ASSERT_TRUE(s.allEnabled());
  const double lastState = s.timestamp;
  for (int k = 0; k < 40; ++k) {  // heartbeats keep coming, no SYNC → no TPDO
    s = bus.read();
    transport.advance(kDt);
    clock.advance(kDt);
  }
  EXPECT_DOUBLE_EQ(s.timestamp, lastState + kDt);  // the last TPDO arrived one tick after that read
  for (const hal::DriveStatus d : s.status) EXPECT_EQ(d, hal::DriveStatus::kLinkLost);
  EXPECT_GT(bus.counters().heartbeatsReceived, 20u);
}

TEST_F(Cia402BusTest, RebootedNodeIsRestartedAndReenabled) {
  hal::JointDriveState s = bringUp();
  ASSERT_TRUE(s.allEnabled());
  const std::uint64_t starts = bus.counters().nmtStartsSent;
  transport.node(0).reboot();
  for (int k = 0; k < 30; ++k) s = tick(s.position);
  EXPECT_GT(bus.counters().nmtStartsSent, starts);
  EXPECT_TRUE(s.allEnabled());
}

TEST_F(Cia402BusTest, QuickStopHolds) {
  hal::JointDriveState s = bringUp();
  EXPECT_EQ(bus.quickStop(), hal::DriveResult::kOk);
  for (int k = 0; k < 3; ++k) s = tick(s.position);
  for (const hal::DriveStatus d : s.status) EXPECT_EQ(d, hal::DriveStatus::kQuickStop);
  const JointVector q = s.position;
  for (int k = 0; k < 50; ++k) s = tick(q + JointVector::Constant(0.1));
  EXPECT_LT((s.position - q).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(bus.disable(), hal::DriveResult::kOk);
  for (int k = 0; k < 3; ++k) s = tick(q);
  for (const hal::DriveStatus d : s.status) EXPECT_EQ(d, hal::DriveStatus::kDisabled);
}

TEST_F(Cia402BusTest, BadTargetsAndBusOffAreResults) {
  bringUp();
  EXPECT_EQ(bus.writePositionTargets(JointVector::Constant(std::nan(""))), hal::DriveResult::kRejected);
  EXPECT_EQ(bus.writePositionTargets(JointVector::Constant(1e6)), hal::DriveResult::kRejected);  // > int32 counts
  transport.setBusOff(true);
  EXPECT_EQ(bus.writePositionTargets(JointVector::Zero()), hal::DriveResult::kIoError);
  EXPECT_GT(bus.counters().sendErrors, 0u);
}

TEST_F(Cia402BusTest, ForeignAndMalformedFramesAreCountedNotApplied) {
  hal::JointDriveState s = bringUp();
  struct Injector : CanTransport {
    CanIo send(const CanFrame&) noexcept override { return CanIo::kOk; }
    CanIo receive(CanFrame& f) noexcept override {
      if (n >= frames.size()) return CanIo::kWouldBlock;
      f = frames[n++];
      return CanIo::kOk;
    }
    std::array<CanFrame, 3> frames{};
    std::size_t n = 0;
  } injector;
  injector.frames[0] = cia402::makeTpdo1(40, {0x0008, 0});  // node 40 is not ours
  injector.frames[1] = cia402::makeTpdo1(11, {0x0008, 0});
  injector.frames[1].dlc = 4;
  injector.frames[2] = cia402::makeEmcy(12, {0x1000, 1});
  injector.frames[2].dlc = 3;
  Cia402Bus other(busConfig(), injector, clock);
  other.read();
  EXPECT_EQ(other.counters().unknownFrames, 1u);
  EXPECT_EQ(other.counters().badLength, 2u);
  EXPECT_TRUE(s.allEnabled());
}

TEST_F(Cia402BusTest, CyclesDoNotAllocate) {
  hal::JointDriveState s = bringUp();
  const JointVector q = s.position;
  test::NoAllocGuard guard;
  for (int k = 0; k < 500; ++k) s = tick(q + JointVector::Constant(1e-4 * k));
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_TRUE(s.allEnabled());
}

TEST_F(Cia402BusTest, EmcyErrorResetCodeIsNotAFault) {
  hal::JointDriveState s = bringUp();
  struct OneFrame : CanTransport {
    CanIo send(const CanFrame&) noexcept override { return CanIo::kOk; }
    CanIo receive(CanFrame& f) noexcept override {
      if (done) return CanIo::kWouldBlock;
      done = true;
      f = cia402::makeEmcy(13, {0x0000, 0});  // "error reset / no error"
      return CanIo::kOk;
    }
    bool done = false;
  } emcyReset;
  Cia402Bus other(busConfig(), emcyReset, clock);
  other.read();
  EXPECT_EQ(other.counters().emcyReceived, 1u);
  EXPECT_EQ(other.lastEmcyCode(2), 0);
  EXPECT_TRUE(s.allEnabled());
}

TEST(Cia402BusConfig, IsValidatedAtStartUp) {
  std::array<sim::Cia402SimNodeParams, 0> none{};
  sim::InProcessCanTransport transport{none};
  sim::SimulatedClock clock;
  Cia402BusConfig c = busConfig();
  c.nodeIds[5] = 11;
  EXPECT_THROW(Cia402Bus(c, transport, clock), std::invalid_argument);
  c = busConfig();
  c.nodeIds[0] = 0;
  EXPECT_THROW(Cia402Bus(c, transport, clock), std::invalid_argument);
  c = busConfig();
  c.scaling[3].countsPerRad = 0.0;
  EXPECT_THROW(Cia402Bus(c, transport, clock), std::invalid_argument);
  c = busConfig();
  c.scaling[3].direction = 2;
  EXPECT_THROW(Cia402Bus(c, transport, clock), std::invalid_argument);
}

/// A transport that hands out a script of results (and frames), then nothing.
struct Scripted : CanTransport {
  CanIo send(const CanFrame&) noexcept override { return sendResult; }
  CanIo receive(CanFrame& f) noexcept override {
    if (n >= script.size()) return CanIo::kWouldBlock;
    const auto& [io, frame] = script[n++];
    if (io == CanIo::kOk) f = frame;
    return io;
  }
  std::vector<std::pair<CanIo, CanFrame>> script;
  std::size_t n = 0;
  CanIo sendResult = CanIo::kOk;
};

TEST(Cia402BusTransport, RemoteRequestsAndErrorFramesDoNotEndATicksReading) {
  sim::SimulatedClock clock(1.0);
  Scripted t;
  // Before: one RTR or error frame ended the tick's receive loop and every frame behind it
  // waited a tick (or was lost in a burst).
  for (std::uint8_t id = 11; id <= 16; ++id) {
    t.script.push_back({CanIo::kIgnored, {}});
    t.script.push_back({CanIo::kOk, cia402::makeHeartbeat(id, cia402::kNmtOperational)});
    t.script.push_back({CanIo::kIgnored, {}});
    t.script.push_back({CanIo::kOk, cia402::makeTpdo1(id, {cia402::statuswordOf(cia402::State::kOperationEnabled), 1000})});
  }
  Cia402Bus bus(busConfig(), t, clock);
  const hal::JointDriveState s = bus.read();
  EXPECT_EQ(bus.counters().ignoredFrames, 12u);
  EXPECT_EQ(bus.counters().tpdoReceived, 6u);
  EXPECT_EQ(bus.counters().heartbeatsReceived, 6u);
  EXPECT_TRUE(s.allEnabled());
}

TEST(Cia402BusTransport, BusOffIsReportedAsEveryDriveLostUntilFramesArriveAgain) {
  sim::SimulatedClock clock(1.0);
  Scripted t;
  auto upAgain = [&] {
    for (std::uint8_t id = 11; id <= 16; ++id) {
      t.script.push_back({CanIo::kOk, cia402::makeHeartbeat(id, cia402::kNmtOperational)});
      t.script.push_back({CanIo::kOk, cia402::makeTpdo1(id, {cia402::statuswordOf(cia402::State::kOperationEnabled), 0})});
    }
  };
  upAgain();
  Cia402Bus bus(busConfig(), t, clock);
  ASSERT_TRUE(bus.read().allEnabled());
  t.script.push_back({CanIo::kBusOff, {}});
  const hal::JointDriveState off = bus.read();
  for (const hal::DriveStatus d : off.status) EXPECT_EQ(d, hal::DriveStatus::kLinkLost);
  EXPECT_TRUE(bus.busOff());
  EXPECT_EQ(bus.counters().busOffEvents, 1u);
  t.sendResult = CanIo::kBusOff;
  EXPECT_EQ(bus.writePositionTargets(JointVector::Zero()), hal::DriveResult::kIoError);  // a result, not silence
  EXPECT_EQ(bus.counters().busOffEvents, 1u);  // the same event
  t.sendResult = CanIo::kOk;
  upAgain();  // the controller restarted: frames again
  EXPECT_TRUE(bus.read().allEnabled());
  EXPECT_FALSE(bus.busOff());
}

}  // namespace
}  // namespace isc::drivers

namespace isc::drivers {
namespace {

/// The drives' own watchdog (docs/bench.md): start() writes each node's consumer heartbeat
/// time over SDO and the host produces the heartbeat with its frames. GIVEN drives in
/// operation WHEN the host stops (kill -9: no frame at all any more) THEN every drive quick
/// stops by itself after the consumer time and powers off after its quick stop, in
/// simulated time (no real clock involved): 50 ms consumer time, 50 ms quick stop.
TEST(Cia402Watchdog, ConfiguredAtStartUpTheDrivesStopByThemselvesWhenTheHostFallsSilent) {
  Cia402BusConfig c = busConfig();
  c.consumerHeartbeatTime = 0.05;
  c.hostHeartbeatPeriod = 0.01;
  c.hostNodeId = 0x7F;
  std::array<sim::Cia402SimNodeParams, 6> params = nodeParams();
  sim::InProcessCanTransport transport{params};
  sim::SimulatedClock clock{1.0};
  Cia402Bus bus(c, transport, clock);
  auto tick = [&](const JointVector& q) {
    (void)bus.read();
    EXPECT_EQ(bus.writePositionTargets(q), hal::DriveResult::kOk);
    transport.advance(kDt);
    clock.advance(kDt);
  };
  ASSERT_EQ(bus.start(), hal::DriveResult::kOk);
  JointVector hold = JointVector::Zero();
  for (int k = 0; k < 15; ++k) tick(hold);
  hold = bus.read().position;
  ASSERT_EQ(bus.enable(), hal::DriveResult::kOk);
  for (int k = 0; k < 200; ++k) tick(hold);  // 200 ms: heartbeats every 10 ms keep them up
  // Every NMT start (start(), and again for a node still booting) goes with its configuration.
  EXPECT_GE(bus.counters().sdoConfirmed, 6u);
  EXPECT_EQ(bus.counters().sdoConfirmed, bus.counters().nmtStartsSent);
  EXPECT_EQ(bus.counters().sdoAborted, 0u);
  EXPECT_GE(bus.counters().hostHeartbeatsSent, 19u);
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_NEAR(transport.node(j).consumerTime(), 0.05, 1e-9);
    EXPECT_EQ(transport.node(j).consumerProducer(), 0x7F);
    EXPECT_EQ(transport.node(j).state(), cia402::State::kOperationEnabled);
  }
  // The host is gone: only the drives' time passes.
  // The last heartbeat went out 0-10 ms before the host stopped: 35 ms later it is < 50 ms old.
  for (int k = 0; k < 35; ++k) transport.advance(kDt);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(transport.node(j).state(), cia402::State::kOperationEnabled);
  for (int k = 0; k < 30; ++k) transport.advance(kDt);  // 65 ms: 50-60 ms old at the event, < 50 ms of quick stop
  for (std::size_t j = 0; j < 6; ++j) {
    EXPECT_EQ(transport.node(j).state(), cia402::State::kQuickStopActive);
    EXPECT_EQ(transport.node(j).heartbeatEvents(), 1u);
  }
  for (int k = 0; k < 60; ++k) transport.advance(kDt);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(transport.node(j).state(), cia402::State::kSwitchOnDisabled);
}

/// GIVEN the consumer configured WHEN the host's heartbeat is missing but its controlwords
/// still come (a lost heartbeat, not a dead host) THEN the drive does not re-enter operation
/// until the heartbeat is back; and an unknown SDO object is refused with an abort.
TEST(Cia402Watchdog, NoOperationWithoutTheHeartbeatAndUnknownObjectsAreRefused) {
  sim::Cia402SimNodeParams p;
  p.nodeId = 5;
  sim::Cia402SimNode node(p);
  struct Sink : sim::CanFrameSink {
    std::vector<CanFrame> frames;
    void deliver(const CanFrame& f) noexcept override { frames.push_back(f); }
  } sink;
  node.onFrame(cia402::makeSdoDownload(5, 0x1017, 0, 100), sink);  // producer time: not writable here
  ASSERT_FALSE(sink.frames.empty());
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  EXPECT_EQ(cia402::decodeSdoResponse(sink.frames.back(), index, sub), -1);
  node.onFrame(cia402::makeSdoDownload(5, cia402::kConsumerHeartbeatIndex, 1, (0x7Fu << 16) | 20u), sink);
  EXPECT_EQ(cia402::decodeSdoResponse(sink.frames.back(), index, sub), 1);
  node.onFrame(cia402::makeNmt(cia402::kNmtStart, 5), sink);
  node.onFrame(cia402::makeHeartbeat(0x7F, cia402::kNmtOperational), sink);
  for (std::uint16_t cw : {cia402::controlword::kShutdown, cia402::controlword::kSwitchOn,
                           cia402::controlword::kEnableOperation}) {
    node.onFrame(cia402::makeRpdo1(5, {cw, 0}), sink);
  }
  ASSERT_EQ(node.state(), cia402::State::kOperationEnabled);
  for (int k = 0; k < 25; ++k) node.advance(kDt, sink);  // 25 ms > 20 ms without the heartbeat
  EXPECT_EQ(node.state(), cia402::State::kQuickStopActive);
  node.onFrame(cia402::makeRpdo1(5, {cia402::controlword::kEnableOperation, 0}), sink);
  EXPECT_EQ(node.state(), cia402::State::kQuickStopActive);  // refused while it is missing
  node.onFrame(cia402::makeHeartbeat(0x7F, cia402::kNmtOperational), sink);
  node.onFrame(cia402::makeRpdo1(5, {cia402::controlword::kEnableOperation, 0}), sink);
  EXPECT_EQ(node.state(), cia402::State::kOperationEnabled);
}

}  // namespace
}  // namespace isc::drivers
