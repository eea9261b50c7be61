// The Virtuose UDP link over loopback through a faulty proxy: nothing bad is ever
// applied, every drop is counted, the link is lost after the timeout and recovers.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

#include "drivers/common/crc32.hpp"
#include "drivers/sim/virtuose_device_simulator.hpp"
#include "drivers/virtuose/virtuose_udp_device.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "tests/support/udp_proxy.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc::drivers {
namespace {

using Action = test::UdpProxy::Action;
namespace w = virtuose::wire;

constexpr double kTimeout = 0.05;

/// A state datagram as a sender of session `session` would frame it.
template <std::size_t N>
void frame(const datagram::FrameSpec& spec, std::uint64_t sequence, const std::uint8_t* payload,
           std::array<std::uint8_t, N>& out, std::uint32_t session = 77) {
  datagram::Header h;
  h.sequence = sequence;
  h.timestampNs = 1;
  h.session = session;
  datagram::encodeFrame(spec, h, payload, out.data());
}

class VirtuoseLink : public ::testing::Test {
 protected:
  void SetUp() override {
    UdpLinkConfig pc;
    pc.peerPort = proxy.driverFacingPort();
    pc.linkTimeout = kTimeout;
    VirtuoseUdpConfig config;
    config.link = pc;
    config.maxForce = 10.0;
    config.maxTorque = 0.5;
    driver = std::make_unique<VirtuoseUdpDevice>(config, clock);
    UdpLinkConfig dev;
    dev.peerPort = proxy.deviceFacingPort();
    dev.linkTimeout = kTimeout;
    device = std::make_unique<sim::VirtuoseDeviceSimulator>(dev, clock);
    proxy.connect(device->localPort(), driver->localPort());
  }

  /// The device publishes y = (x, 0, 0, 0); the proxy forwards it (with its script).
  void publish(double x, bool deadman = true) {
    hal::HapticVector y = hal::HapticVector::Zero();
    y[0] = x;
    ASSERT_TRUE(device->publish(y, hal::HapticVector::Zero(), {deadman, false}, false));
    proxy.pump(1);
  }
  hal::HapticState readAccepted(std::uint64_t accepted) {
    return test::readUntil([&] { return driver->read(); },
                           [&](const hal::HapticState&) { return driver->counters().accepted >= accepted; });
  }

  sim::SimulatedClock clock{100.0};
  test::UdpProxy proxy;
  std::unique_ptr<VirtuoseUdpDevice> driver;
  std::unique_ptr<sim::VirtuoseDeviceSimulator> device;
};

TEST_F(VirtuoseLink, GivenNoDatagramYetThenLinkLost) {
  EXPECT_EQ(driver->read().status, hal::HapticLinkStatus::kLinkLost);
}

TEST_F(VirtuoseLink, StateAndCommandTravelBothWays) {
  publish(0.01);
  const hal::HapticState s = readAccepted(1);
  EXPECT_EQ(s.status, hal::HapticLinkStatus::kOk);
  EXPECT_DOUBLE_EQ(s.position[0], 0.01);
  EXPECT_TRUE(s.buttons.deadman);
  EXPECT_EQ(s.sequence, 1u);

  hal::HapticCommand c;
  c.force << 20.0, -1.0, 2.0, -3.0;  // clamped to 10 N and 0.5 Nm
  ASSERT_EQ(driver->write(c), hal::HapticWriteResult::kOk);
  proxy.pump();
  test::readUntil([&] { return device->poll(); }, [](bool fresh) { return fresh; });
  EXPECT_EQ(device->appliedForce(), (hal::HapticVector() << 10.0, -1.0, 2.0, -0.5).finished());

  c.force[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(driver->write(c), hal::HapticWriteResult::kRejected);
}

TEST_F(VirtuoseLink, WithoutDeadmanForcesAreSentDisabled) {
  publish(0.0, /*deadman=*/false);
  readAccepted(1);
  hal::HapticCommand c;
  c.force << 1.0, 1.0, 1.0, 0.1;
  ASSERT_EQ(driver->write(c), hal::HapticWriteResult::kOk);
  proxy.pump();
  test::readUntil([&] { return device->poll(); }, [](bool fresh) { return fresh; });
  EXPECT_EQ(device->appliedForce(), hal::HapticVector::Zero());
}

TEST_F(VirtuoseLink, DroppedDatagramKeepsThePreviousState) {
  publish(0.01);
  readAccepted(1);
  proxy.script({Action::kDrop});
  publish(0.02);
  const hal::HapticState s = driver->read();
  EXPECT_DOUBLE_EQ(s.position[0], 0.01);
  EXPECT_EQ(driver->counters().received, 1u);
  publish(0.03);
  EXPECT_DOUBLE_EQ(readAccepted(2).position[0], 0.03);
}

TEST_F(VirtuoseLink, DuplicateIsCountedStale) {
  proxy.script({Action::kDuplicate});
  publish(0.01);
  test::readUntil([&] { return driver->read(); },
                  [&](const hal::HapticState&) { return driver->counters().received >= 2; });
  EXPECT_EQ(driver->counters().accepted, 1u);
  EXPECT_EQ(driver->counters().stale, 1u);
}

TEST_F(VirtuoseLink, ReorderedAndDelayedDatagramsAreNeverApplied) {
  proxy.script({Action::kHold});  // A held, B overtakes it
  publish(0.01);
  publish(0.02);
  EXPECT_DOUBLE_EQ(readAccepted(1).position[0], 0.02);
  proxy.releaseHeld();  // A arrives late
  const hal::HapticState s = test::readUntil([&] { return driver->read(); },
                                             [&](const hal::HapticState&) { return driver->counters().stale >= 1; });
  EXPECT_DOUBLE_EQ(s.position[0], 0.02);
  EXPECT_EQ(driver->counters().stale, 1u);
  EXPECT_EQ(s.sequence, 2u);
}

TEST_F(VirtuoseLink, CorruptedDatagramFailsTheChecksum) {
  proxy.script({Action::kCorrupt});
  publish(0.05);
  const hal::HapticState s = test::readUntil([&] { return driver->read(); },
                                             [&](const hal::HapticState&) { return driver->counters().received >= 1; });
  EXPECT_EQ(driver->counters().badChecksum, 1u);
  EXPECT_EQ(driver->counters().accepted, 0u);
  EXPECT_EQ(s.status, hal::HapticLinkStatus::kLinkLost);
  EXPECT_DOUBLE_EQ(s.position[0], 0.0);
}

TEST_F(VirtuoseLink, ForeignSenderIsIgnoredAndCannotAdvanceTheSequence) {
  UdpSocket foreign("127.0.0.1", 0);
  w::StatePayload p{{0.9, 0, 0, 0}, {0, 0, 0, 0}, w::kButtonDeadman, w::kDeviceOk, {}};
  std::array<std::uint8_t, sizeof(w::StatePayload)> payload{};
  w::encodeState(p, payload.data());
  std::array<std::uint8_t, w::kStateFrame.datagramSize()> forged{};
  frame(w::kStateFrame, 1000000, payload.data(), forged);
  ASSERT_TRUE(foreign.sendTo(makeAddress("127.0.0.1", driver->localPort()), forged.data(), forged.size()));
  test::readUntil([&] { return driver->read(); },
                  [&](const hal::HapticState&) { return driver->counters().received >= 1; });
  EXPECT_EQ(driver->counters().wrongPeer, 1u);
  publish(0.01);  // sequence 1 from the real device is still accepted
  EXPECT_DOUBLE_EQ(readAccepted(1).position[0], 0.01);
}

TEST_F(VirtuoseLink, MalformedDatagramsFromThePeerAreCountedByKind) {
  w::StatePayload p{{0.7, 0, 0, 0}, {0, 0, 0, 0}, 0, w::kDeviceOk, {}};
  std::array<std::uint8_t, sizeof(w::StatePayload)> payload{};
  w::encodeState(p, payload.data());
  std::array<std::uint8_t, 1024> big{};
  frame(w::kStateFrame, 5, payload.data(), big);
  const std::size_t size = w::kStateFrame.datagramSize();

  proxy.injectToDriver(big.data(), size - 1);  // short
  proxy.injectToDriver(big.data(), 600);       // oversized (beyond the receive buffer)
  datagram::FrameSpec wrongMagic = w::kStateFrame;
  wrongMagic.magic = 0x4A435349u;
  std::array<std::uint8_t, 1024> other{};
  frame(wrongMagic, 6, payload.data(), other);
  proxy.injectToDriver(other.data(), size);
  datagram::FrameSpec wrongType = w::kStateFrame;
  wrongType.type = w::kCommand;
  frame(wrongType, 7, payload.data(), other);
  proxy.injectToDriver(other.data(), size);
  frame(w::kStateFrame, 9, payload.data(), other);
  other[4] = 1;  // version 1 (before sessions), CRC made valid again
  const std::uint32_t crc = crc32(other.data(), size - 4);
  for (std::size_t i = 0; i < 4; ++i) other[size - 4 + i] = static_cast<std::uint8_t>(crc >> (8 * i));
  proxy.injectToDriver(other.data(), size);
  other[4] = 3;  // another version, CRC now wrong
  proxy.injectToDriver(other.data(), size);
  p.position[1] = std::numeric_limits<double>::infinity();
  w::encodeState(p, payload.data());
  frame(w::kStateFrame, 8, payload.data(), other);
  proxy.injectToDriver(other.data(), size);

  const hal::HapticState s = test::readUntil([&] { return driver->read(); },
                                             [&](const hal::HapticState&) { return driver->counters().received >= 7; });
  const LinkCounters& c = driver->counters();
  EXPECT_EQ(c.badSize, 2u);
  EXPECT_EQ(c.badMagic, 1u);
  EXPECT_EQ(c.badType, 1u);
  EXPECT_EQ(c.badVersion, 1u);
  EXPECT_EQ(c.badChecksum, 1u);
  EXPECT_EQ(c.badValue, 1u);
  EXPECT_EQ(c.accepted, 0u);
  EXPECT_EQ(s.status, hal::HapticLinkStatus::kLinkLost);
}

TEST_F(VirtuoseLink, AQueueOfStatesIsDrainedInOneTickAndTheNewestTaken) {
  w::StatePayload p{{0.1, 0, 0, 0}, {0, 0, 0, 0}, 0, w::kDeviceOk, {}};
  std::array<std::uint8_t, sizeof(w::StatePayload)> payload{};
  std::array<std::uint8_t, w::kStateFrame.datagramSize()> out{};
  for (std::uint64_t seq = 1; seq <= 20; ++seq) {  // 20 ms of states behind a stalled reader
    p.position[0] = 0.001 * static_cast<double>(seq);
    w::encodeState(p, payload.data());
    frame(w::kStateFrame, seq, payload.data(), out);
    proxy.injectToDriver(out.data(), out.size());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const hal::HapticState s = driver->read();
  EXPECT_EQ(driver->counters().received, 20u);
  EXPECT_EQ(driver->counters().accepted, 1u);
  EXPECT_EQ(driver->counters().superseded, 19u);
  EXPECT_EQ(s.sequence, 20u);
  EXPECT_DOUBLE_EQ(s.position[0], 0.020);  // the newest, not a state 19 datagrams old
  EXPECT_EQ(driver->counters().floods, 0u);
}

TEST_F(VirtuoseLink, UnderAFloodEveryTickTakesTheNewestStateOfThatTick) {
  w::StatePayload p{{0.0, 0, 0, 0}, {0, 0, 0, 0}, w::kButtonDeadman, w::kDeviceOk, {}};
  std::array<std::uint8_t, sizeof(w::StatePayload)> payload{};
  std::array<std::uint8_t, w::kStateFrame.datagramSize()> out{};
  std::uint64_t seq = 0;
  for (int tick = 0; tick < 10; ++tick) {
    const std::uint64_t firstOfTick = seq + 1;
    for (int k = 0; k < 50; ++k) {  // 50 datagrams a tick, as in the review's probe
      p.position[0] = static_cast<double>(++seq);
      w::encodeState(p, payload.data());
      frame(w::kStateFrame, seq, payload.data(), out);
      proxy.injectToDriver(out.data(), out.size());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    const hal::HapticState s = driver->read();
    // Whatever the kernel kept of the burst, the state used is from this tick's burst,
    // never one left over from earlier ticks (the old 8-per-tick drain ran 36 behind).
    EXPECT_GE(s.sequence, firstOfTick) << "tick " << tick;
    clock.advance(0.001);
  }
  const LinkCounters& c = driver->counters();
  EXPECT_EQ(c.accepted, 10u);
  EXPECT_EQ(c.received, c.accepted + c.superseded);  // nothing left unexplained
}

TEST(VirtuoseLinkFlood, ReachingThePerTickCapMeansTheStateIsNotTrustedThatTick) {
  sim::SimulatedClock clock{1.0};
  test::UdpProxy proxy;
  UdpLinkConfig pc;
  pc.peerPort = proxy.driverFacingPort();
  pc.maxDatagramsPerTick = 8;
  pc.receiveBufferBytes = 1 << 18;  // larger than the cap, so a backlog can form
  VirtuoseUdpConfig config;
  config.link = pc;
  VirtuoseUdpDevice driver(config, clock);
  UdpLinkConfig dev;
  dev.peerPort = proxy.deviceFacingPort();
  sim::VirtuoseDeviceSimulator device(dev, clock);
  proxy.connect(device.localPort(), driver.localPort());
  w::StatePayload p{{0.2, 0, 0, 0}, {0, 0, 0, 0}, w::kButtonDeadman, w::kDeviceOk, {}};
  std::array<std::uint8_t, sizeof(w::StatePayload)> payload{};
  w::encodeState(p, payload.data());
  std::array<std::uint8_t, w::kStateFrame.datagramSize()> out{};
  for (std::uint64_t seq = 1; seq <= 50; ++seq) {
    frame(w::kStateFrame, seq, payload.data(), out);
    proxy.injectToDriver(out.data(), out.size());
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const hal::HapticState s = driver.read();
  EXPECT_EQ(driver.counters().received, 8u);
  EXPECT_EQ(driver.counters().floods, 1u);
  EXPECT_EQ(s.status, hal::HapticLinkStatus::kLinkLost);  // more is waiting: this is not the newest
}

TEST_F(VirtuoseLink, ASequenceOf2To64MinusOneCannotLockTheLinkOut) {
  publish(0.01);
  ASSERT_EQ(readAccepted(1).sequence, 1u);
  w::StatePayload p{{0.9, 0, 0, 0}, {0, 0, 0, 0}, w::kButtonDeadman, w::kDeviceOk, {}};
  std::array<std::uint8_t, sizeof(w::StatePayload)> payload{};
  w::encodeState(p, payload.data());
  std::array<std::uint8_t, w::kStateFrame.datagramSize()> out{};
  // Forged from the peer's address, in the device's own session: refused as too far ahead.
  datagram::Header h;
  h.sequence = std::numeric_limits<std::uint64_t>::max();
  h.session = device->session();
  h.timestampNs = 1;
  datagram::encodeFrame(w::kStateFrame, h, payload.data(), out.data());
  proxy.injectToDriver(out.data(), out.size());
  test::readUntil([&] { return driver->read(); },
                  [&](const hal::HapticState&) { return driver->counters().tooFarAhead >= 1; });
  publish(0.02);
  const hal::HapticState s = readAccepted(2);
  EXPECT_DOUBLE_EQ(s.position[0], 0.02);
  EXPECT_EQ(s.status, hal::HapticLinkStatus::kOk);
}

TEST_F(VirtuoseLink, ARebootedDeviceIsTakenBackAfterOneLinkTimeout) {
  publish(0.01);
  readAccepted(1);
  for (int k = 0; k < 5; ++k) {
    clock.advance(0.001);
    publish(0.01);
  }
  readAccepted(2);
  // The device reboots: a new simulator is a new session, counting from 1 again.
  UdpLinkConfig dev;
  dev.peerPort = proxy.deviceFacingPort();
  dev.linkTimeout = kTimeout;
  device.reset();
  device = std::make_unique<sim::VirtuoseDeviceSimulator>(dev, clock);
  proxy.connect(device->localPort(), driver->localPort());
  publish(0.03);
  test::readUntil([&] { return driver->read(); },
                  [&](const hal::HapticState&) { return driver->counters().otherSession >= 1; });
  clock.advance(kTimeout + 0.001);  // the old session's silence
  publish(0.04);
  const hal::HapticState s = readAccepted(3);
  EXPECT_DOUBLE_EQ(s.position[0], 0.04);
  EXPECT_EQ(driver->counters().restarts, 1u);
}

TEST_F(VirtuoseLink, TheRoundTripIsMeasuredFromTheDevicesEchoOfOurSendTimes) {
  publish(0.01);
  EXPECT_LT(readAccepted(1).roundTripDelay, 0.0);  // nothing measured yet
  hal::HapticCommand c;
  ASSERT_EQ(driver->write(c), hal::HapticWriteResult::kOk);  // sent at T
  proxy.pump(0);
  clock.advance(0.0025);  // on the wire to the device
  test::readUntil([&] { return device->poll(); }, [](bool fresh) { return fresh; });
  clock.advance(0.0005);  // the device's own turn-around, which the echo reports and the round trip leaves out
  publish(0.01);
  clock.advance(0.0015);  // on the wire back
  const hal::HapticState s = readAccepted(2);
  EXPECT_NEAR(s.roundTripDelay, 0.004, 1e-6);
}

TEST(VirtuoseUdpDeviceConfig, IsValidatedAtStartUp) {
  sim::SimulatedClock clock;
  VirtuoseUdpConfig config;
  EXPECT_THROW(VirtuoseUdpDevice(config, clock), std::invalid_argument);  // no peer port
  config.link.peerPort = 9;
  config.link.linkTimeout = 0.0;
  EXPECT_THROW(VirtuoseUdpDevice(config, clock), std::invalid_argument);
  config.link.linkTimeout = 0.05;
  config.link.localAddress = "not-an-address";
  EXPECT_THROW(VirtuoseUdpDevice(config, clock), std::runtime_error);
}

TEST_F(VirtuoseLink, LinkLostAfterTimeoutThenRecovers) {
  publish(0.01);
  ASSERT_EQ(readAccepted(1).status, hal::HapticLinkStatus::kOk);
  proxy.setBlackhole(true);
  clock.advance(kTimeout * 0.9);
  publish(0.02);
  EXPECT_EQ(driver->read().status, hal::HapticLinkStatus::kOk);
  clock.advance(kTimeout * 0.2);
  EXPECT_EQ(driver->read().status, hal::HapticLinkStatus::kLinkLost);
  EXPECT_EQ(driver->counters().linkLostEvents, 1u);
  hal::HapticCommand c;
  c.force << 1.0, 0.0, 0.0, 0.0;
  EXPECT_EQ(driver->write(c), hal::HapticWriteResult::kOk);  // link lost: sent with forces disabled
  proxy.pump();
  test::readUntil([&] { return device->poll(); }, [](bool fresh) { return fresh; });
  EXPECT_EQ(device->appliedForce(), hal::HapticVector::Zero());

  proxy.setBlackhole(false);
  publish(0.03);
  const hal::HapticState s = readAccepted(2);
  EXPECT_EQ(s.status, hal::HapticLinkStatus::kOk);
  EXPECT_DOUBLE_EQ(s.position[0], 0.03);
}

TEST_F(VirtuoseLink, DeviceFaultIsReported) {
  ASSERT_TRUE(device->publish(hal::HapticVector::Zero(), hal::HapticVector::Zero(), {true, true}, true));
  proxy.pump(1);
  const hal::HapticState s = readAccepted(1);
  EXPECT_EQ(s.status, hal::HapticLinkStatus::kFault);
  EXPECT_TRUE(s.buttons.estop);
}

TEST_F(VirtuoseLink, ReadAndWriteDoNotAllocate) {
  publish(0.01);
  readAccepted(1);
  hal::HapticCommand c;
  c.force << 1.0, 2.0, 3.0, 0.1;
  test::NoAllocGuard guard;
  for (int k = 0; k < 200; ++k) {
    device->publish(hal::HapticVector::Constant(0.001 * k), hal::HapticVector::Zero(), {true, false}, false);
    proxy.pump();
    const hal::HapticState s = driver->read();
    EXPECT_EQ(driver->write(c), hal::HapticWriteResult::kOk);
    proxy.pump();
    device->poll();
    clock.advance(0.001);
    (void)s;
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(driver->counters().accepted, 100u);
}

TEST(VirtuoseLinkAuthenticated, OnlyDatagramsUnderTheSharedKeyAreTaken) {
  sim::SimulatedClock clock{1.0};
  datagram::Key key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(0xA5 ^ i);
  datagram::Key wrong = key;
  wrong[0] ^= 0xFF;
  auto run = [&](const datagram::Key& deviceKey) {
    test::UdpProxy proxy;
    UdpLinkConfig pc;
    pc.peerPort = proxy.driverFacingPort();
    pc.key = key;
    VirtuoseUdpConfig config;
    config.link = pc;
    VirtuoseUdpDevice driver(config, clock);
    UdpLinkConfig dev;
    dev.peerPort = proxy.deviceFacingPort();
    dev.key = deviceKey;
    sim::VirtuoseDeviceSimulator device(dev, clock);
    proxy.connect(device.localPort(), driver.localPort());
    hal::HapticVector y = hal::HapticVector::Zero();
    y[0] = 0.03;
    EXPECT_TRUE(device.publish(y, hal::HapticVector::Zero(), {true, false}, false));
    proxy.pump(1);
    const hal::HapticState s =
        test::readUntil([&] { return driver.read(); }, [&](const hal::HapticState&) { return driver.counters().received >= 1; });
    return std::make_pair(s, driver.counters());
  };
  const auto [good, goodCounters] = run(key);
  EXPECT_EQ(good.status, hal::HapticLinkStatus::kOk);
  EXPECT_DOUBLE_EQ(good.position[0], 0.03);
  const auto [bad, badCounters] = run(wrong);
  EXPECT_EQ(bad.status, hal::HapticLinkStatus::kLinkLost);
  EXPECT_EQ(badCounters.badAuth, 1u);
  EXPECT_EQ(badCounters.accepted, 0u);
}

}  // namespace
}  // namespace isc::drivers
