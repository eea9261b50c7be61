// The Virtuose UDP command's coupling mode (docs/protocols.md, docs/haptics.md): the set-point
// and the coupling's parameters on the wire, every field checked with a counted reason, and the
// gateway's stand-in rendering the coupling on its own samples — DeviceCoupling's τ bit for bit
// without delay, and within the reservoir with the set-points delayed, jittered and lost.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <string_view>

#include "control/haptics/device_coupling.hpp"
#include "drivers/sim/datagram_delay_line.hpp"
#include "drivers/sim/simulated_clock.hpp"
#include "drivers/sim/virtuose_device_simulator.hpp"
#include "drivers/virtuose/virtuose_udp_device.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/udp_proxy.hpp"

namespace isc::drivers {
namespace {

namespace w = virtuose::wire;
constexpr double kT = 1e-3;

w::CommandPayload couplingCommand() {
  w::CommandPayload c{};
  c.mode = w::kModeCoupling;
  c.flags = w::kFlagForcesEnabled;
  for (int i = 0; i < 4; ++i) {
    c.setPoint[i] = 0.01 * (i + 1);
    c.stiffness[i] = 150.0;
    c.damping[i] = 5.0;
    c.maxForce[i] = 30.0;
  }
  c.maxEnergy = 0.5;
  c.initialEnergy = 0.05;
  return c;
}

w::CommandReject roundTrip(const w::CommandPayload& c, w::CommandPayload& back) {
  std::array<std::uint8_t, sizeof(w::CommandPayload)> b{};
  w::encodeCommand(c, b.data());
  const bool ok = w::decodeCommand(b.data(), back);
  const auto reason = static_cast<w::CommandReject>(w::classifyCommand(b.data()));
  EXPECT_EQ(ok, reason == w::CommandReject::kNone);
  return reason;
}

TEST(VirtuoseCouplingWire, BothModesRoundTripFieldForField) {
  w::CommandPayload back{};
  const w::CommandPayload c = couplingCommand();
  ASSERT_EQ(roundTrip(c, back), w::CommandReject::kNone);
  EXPECT_EQ(back.mode, w::kModeCoupling);
  EXPECT_EQ(back.flags, w::kFlagForcesEnabled);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(back.setPoint[i], c.setPoint[i]);
    EXPECT_EQ(back.stiffness[i], 150.0);
    EXPECT_EQ(back.damping[i], 5.0);
    EXPECT_EQ(back.maxForce[i], 30.0);
  }
  EXPECT_EQ(back.maxEnergy, 0.5);
  EXPECT_EQ(back.initialEnergy, 0.05);

  w::CommandPayload force{};
  force.force[0] = 1.5;
  force.force[3] = -0.25;
  force.flags = w::kFlagForcesEnabled;
  ASSERT_EQ(roundTrip(force, back), w::CommandReject::kNone);
  EXPECT_EQ(back.mode, w::kModeForce);
  EXPECT_EQ(back.force[0], 1.5);
  EXPECT_EQ(back.force[3], -0.25);
  // The layout is documented byte for byte (docs/protocols.md): the mode at 36, ψ at 40, E(0) at 176.
  std::array<std::uint8_t, sizeof(w::CommandPayload)> b{};
  w::encodeCommand(c, b.data());
  EXPECT_EQ(b[36], w::kModeCoupling);
  double psi0 = 0.0, e0 = 0.0;
  std::memcpy(&psi0, b.data() + 40, 8);
  std::memcpy(&e0, b.data() + 176, 8);
  EXPECT_EQ(psi0, 0.01);
  EXPECT_EQ(e0, 0.05);
}

TEST(VirtuoseCouplingWire, EveryFieldOutOfRangeIsRefusedWithItsReason) {
  using R = w::CommandReject;
  constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  struct Case {
    const char* what;
    void (*spoil)(w::CommandPayload&);
    R reason;
  };
  const Case cases[] = {
      {"NaN force", [](w::CommandPayload& c) { c.force[2] = kNan; }, R::kNonFiniteForce},
      {"unknown flag", [](w::CommandPayload& c) { c.flags = 2; }, R::kUnknownFlags},
      {"mode 2", [](w::CommandPayload& c) { c.mode = 2; }, R::kUnknownMode},
      {"reserved byte", [](w::CommandPayload& c) { c.reserved[1] = 1; }, R::kReservedNotZero},
      {"force mode with a set-point",
       [](w::CommandPayload& c) {
         c.mode = w::kModeForce;
       },
       R::kCouplingFieldsInForceMode},
      {"NaN set-point", [](w::CommandPayload& c) { c.setPoint[1] = kNan; }, R::kSetPoint},
      {"set-point beyond 10", [](w::CommandPayload& c) { c.setPoint[3] = -10.5; }, R::kSetPoint},
      {"zero stiffness", [](w::CommandPayload& c) { c.stiffness[0] = 0.0; }, R::kStiffness},
      {"infinite stiffness", [](w::CommandPayload& c) { c.stiffness[3] = kInf; }, R::kStiffness},
      {"negative damping", [](w::CommandPayload& c) { c.damping[2] = -1.0; }, R::kDamping},
      {"damping beyond 1e3", [](w::CommandPayload& c) { c.damping[1] = 2e3; }, R::kDamping},
      {"max force 0", [](w::CommandPayload& c) { c.maxForce[0] = 0.0; }, R::kMaxForce},
      {"max force NaN", [](w::CommandPayload& c) { c.maxForce[3] = kNan; }, R::kMaxForce},
      {"E_max beyond 100", [](w::CommandPayload& c) { c.maxEnergy = 101.0; }, R::kMaxEnergy},
      {"E_max NaN", [](w::CommandPayload& c) { c.maxEnergy = kNan; }, R::kMaxEnergy},
      {"E(0) above E_max", [](w::CommandPayload& c) { c.initialEnergy = 0.6; }, R::kInitialEnergy},
      {"E(0) negative", [](w::CommandPayload& c) { c.initialEnergy = -0.01; }, R::kInitialEnergy},
      {"E(0) NaN", [](w::CommandPayload& c) { c.initialEnergy = kNan; }, R::kInitialEnergy},
  };
  for (const Case& k : cases) {
    w::CommandPayload c = couplingCommand();
    k.spoil(c);
    w::CommandPayload back{};
    EXPECT_EQ(roundTrip(c, back), k.reason) << k.what << " (got " << w::toString(roundTrip(c, back)) << ")";
    EXPECT_STRNE(w::toString(k.reason), "unknown");
  }
  // A force-mode command must leave every coupling field zero, each one checked.
  for (int field = 0; field < 6; ++field) {
    w::CommandPayload c{};
    if (field == 0) c.stiffness[2] = 1.0;
    if (field == 1) c.damping[0] = 1.0;
    if (field == 2) c.maxForce[1] = 1.0;
    if (field == 3) c.maxEnergy = 1.0;
    if (field == 4) c.initialEnergy = 1.0;
    if (field == 5) c.setPoint[0] = 1e-9;
    w::CommandPayload back{};
    EXPECT_EQ(roundTrip(c, back), R::kCouplingFieldsInForceMode) << field;
  }
}

/// The wire's ranges are the firmware's declared ones: a config that loads is a datagram the
/// device accepts, and nothing the device accepts is outside what the config allows.
TEST(VirtuoseCouplingWire, TheRangesAreTheDeclaredParameterRanges) {
  auto range = [](auto list, std::string_view key) {
    for (const auto& p : list) {
      if (p.key == key) return p.range;
    }
    ADD_FAILURE() << key;
    return Interval::closed(0, 0);
  };
  const auto master = MasterCouplingParameters::parameters();
  const auto pspm = PspmParameters::parameters();
  EXPECT_EQ(range(master, "stiffness").min, w::kMinStiffness);
  EXPECT_EQ(range(master, "stiffness").max, w::kMaxStiffness);
  EXPECT_EQ(range(master, "damping").min, w::kMinDamping);
  EXPECT_EQ(range(master, "damping").max, w::kMaxDamping);
  EXPECT_EQ(range(master, "max_force").min, w::kMinMaxForce);
  EXPECT_EQ(range(master, "max_force").max, w::kMaxMaxForce);
  EXPECT_EQ(range(pspm, "max_energy_j").max, w::kMaxMaxEnergy);
  EXPECT_EQ(range(pspm, "initial_energy_j").max, w::kMaxMaxEnergy);
}

TEST(DatagramDelayLine, HoldsEachDatagramItsDelayDropsItsShareAndRepeatsWithTheSeed) {
  sim::DatagramDelayLine line(3);
  const std::uint8_t bytes[4] = {1, 2, 3, 4};
  sim::WireCondition c;
  c.delay = 0.050;
  ASSERT_TRUE(line.push(bytes, 4, true, 1.000, c));
  sim::DatagramDelayLine::Datagram d;
  EXPECT_FALSE(line.pop(1.049, d));
  ASSERT_TRUE(line.pop(1.050, d));
  EXPECT_EQ(d.size, 4u);
  EXPECT_EQ(d.data[3], 4);
  EXPECT_TRUE(d.fromPeer);

  auto dropped = [](std::uint64_t seed) {
    sim::DatagramDelayLine l(seed);
    sim::WireCondition lossy;
    lossy.loss = 0.5;
    lossy.jitter = 0.005;
    const std::uint8_t b[1] = {0};
    std::uint64_t pattern = 0;
    sim::DatagramDelayLine::Datagram out;
    for (int k = 0; k < 20000; ++k) {
      const bool kept = l.push(b, 1, true, k * kT, lossy);
      if (k < 64) pattern = pattern << 1 | (kept ? 1u : 0u);
      while (l.pop(k * kT, out)) {
      }
    }
    EXPECT_NEAR(static_cast<double>(l.lost()) / 20000.0, 0.5, 0.02);
    return pattern;
  };
  EXPECT_EQ(dropped(5), dropped(5));
  EXPECT_NE(dropped(5), dropped(6));

  sim::DatagramDelayLine full(1);
  sim::WireCondition forever;
  forever.delay = 10.0;
  for (std::size_t k = 0; k < sim::DatagramDelayLine::kCapacity; ++k) ASSERT_TRUE(full.push(bytes, 4, true, 0.0, forever));
  EXPECT_FALSE(full.push(bytes, 4, true, 0.0, forever));
  EXPECT_EQ(full.overflowed(), 1u);
}

/// The firmware's driver and the gateway's stand-in over loopback (through the test proxy,
/// forwarding everything), on one simulated clock, one period at a time.
class CouplingAtTheGateway : public ::testing::Test {
 protected:
  void SetUp() override {
    UdpLinkConfig pc;
    pc.peerPort = proxy.driverFacingPort();
    pc.linkTimeout = 0.05;
    VirtuoseUdpConfig config;
    config.link = pc;
    config.maxForce = 30.0;
    config.maxTorque = 3.0;
    config.coupling.atDevice = true;
    config.coupling.stiffness = law.K_M;
    config.coupling.damping = law.B_M;
    config.coupling.maxForce = law.tau_max;
    config.coupling.maxEnergy = pspm.E_max;
    config.coupling.initialEnergy = pspm.E_0;
    driver = std::make_unique<VirtuoseUdpDevice>(config, clock);
    UdpLinkConfig dev;
    dev.peerPort = proxy.deviceFacingPort();
    dev.linkTimeout = 0.05;
    device = std::make_unique<sim::VirtuoseDeviceSimulator>(dev, clock, kT, 9);
    proxy.connect(device->localPort(), driver->localPort());
  }

  static PspmParameters pspmParameters() {
    PspmParameters p;
    p.E_0 = 0.05;
    p.E_max = 0.5;
    return p;
  }

  /// One period: the device publishes y_k, the firmware reads it and sends ψ, the device
  /// takes the newest command that has arrived and renders on y_k. Returns τ_k.
  hal::HapticVector period(const hal::HapticVector& y, const hal::HapticVector& psi, bool enabled = true) {
    EXPECT_TRUE(device->publish(y, hal::HapticVector::Zero(), {true, false}, false));
    proxy.pump();
    (void)driver->read();
    hal::HapticCommand c;
    c.force = hal::HapticVector::Constant(99.0);  // the firmware's replica: the device ignores it
    c.forcesEnabled = enabled;
    c.setPoint = psi;
    EXPECT_EQ(driver->write(c), hal::HapticWriteResult::kOk);
    proxy.pump();
    (void)device->poll();
    const hal::HapticVector tau = device->render(y, true);
    clock.advance(kT);
    return tau;
  }

  MasterCouplingParameters law{};
  PspmParameters pspm = pspmParameters();
  sim::SimulatedClock clock{100.0};
  test::UdpProxy proxy;
  std::unique_ptr<VirtuoseUdpDevice> driver;
  std::unique_ptr<sim::VirtuoseDeviceSimulator> device;
};

TEST_F(CouplingAtTheGateway, WithoutDelayItRendersDeviceCouplingsForceBitForBit) {
  auto handle = [](int k) {
    hal::HapticVector y;
    for (int i = 0; i < 4; ++i) y[i] = 0.03 * std::sin(0.002 * k * (i + 1) + i);
    return y;
  };
  // The reference: DeviceCoupling fed what the device end has, the same samples and set-points.
  DeviceCoupling reference(law, kT, pspm);
  reference.reset(handle(0));
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> jump(-0.08, 0.08);
  hal::HapticVector psi = hal::HapticVector::Zero();
  int modulated = 0;
  for (int k = 0; k < 3000; ++k) {
    const hal::HapticVector y = handle(k);
    if (k % 400 == 0) {
      for (int i = 0; i < 4; ++i) psi[i] = jump(rng);
    }
    const hal::HapticVector tau = period(y, psi);
    const MasterVector expected = reference.step(y, psi, true);
    ASSERT_TRUE(device->sample().commandFresh && device->sample().coupling) << "period " << k;
    ASSERT_EQ(tau, expected) << "period " << k;
    ASSERT_EQ(device->sample().psiBar, reference.psiBar()) << "period " << k;
    ASSERT_EQ(device->sample().reservoir, reference.reservoir()) << "period " << k;
    modulated += reference.psiBar() != psi;
  }
  EXPECT_GT(modulated, 10) << "the reservoir must have acted, or the equality says little";
  EXPECT_EQ(device->parameterAdoptions(), 1u);
  EXPECT_EQ(device->counters().badValue, 0u);
}

TEST_F(CouplingAtTheGateway, ABadDatagramIsCountedByItsReasonAndChangesNothing) {
  hal::HapticVector y = hal::HapticVector::Zero();
  for (int k = 0; k < 20; ++k) period(y, hal::HapticVector::Constant(0.01));
  const hal::HapticVector before = device->render(y, true);
  // Framed as the driver would, with a stiffness the device does not accept.
  w::CommandPayload bad{};
  bad.mode = w::kModeCoupling;
  for (int i = 0; i < 4; ++i) {
    bad.stiffness[i] = 150.0;
    bad.damping[i] = 5.0;
    bad.maxForce[i] = 30.0;
  }
  bad.stiffness[1] = -3.0;
  bad.maxEnergy = 0.5;
  std::array<std::uint8_t, sizeof(w::CommandPayload)> payload{};
  w::encodeCommand(bad, payload.data());
  std::array<std::uint8_t, w::kCommandFrame.datagramSize()> frame{};
  datagram::Header h;
  h.sequence = 1u << 20;  // whatever: the value check comes first
  h.timestampNs = 1;
  h.session = 5;
  datagram::encodeFrame(w::kCommandFrame, h, payload.data(), frame.data());
  proxy.injectToDevice(frame.data(), frame.size());
  EXPECT_FALSE(device->poll());
  EXPECT_EQ(device->rejected(w::CommandReject::kStiffness), 1u);
  EXPECT_EQ(device->counters().badValue, 1u);
  EXPECT_EQ(device->render(y, true), before);
}

TEST_F(CouplingAtTheGateway, ReleasedDeadmanSilentLinkOrForcesOffApplyNothing) {
  hal::HapticVector y = hal::HapticVector::Constant(0.02);
  for (int k = 0; k < 30; ++k) period(y, hal::HapticVector::Zero());
  EXPECT_NE(device->render(y, true), hal::HapticVector::Zero()) << "K_M (ψ − y) pulls the handle back";
  EXPECT_EQ(device->render(y, false), hal::HapticVector::Zero()) << "the device's own deadman";
  for (int k = 0; k < 5; ++k) period(y, hal::HapticVector::Zero(), /*enabled=*/false);
  EXPECT_EQ(device->render(y, true), hal::HapticVector::Zero()) << "the firmware's forces off";
  for (int k = 0; k < 5; ++k) period(y, hal::HapticVector::Zero());
  EXPECT_NE(device->render(y, true), hal::HapticVector::Zero());
  clock.advance(0.051);  // nothing for the link timeout
  (void)device->poll();
  EXPECT_EQ(device->render(y, true), hal::HapticVector::Zero()) << "a silent link";
}

/// The device with mass, held by a hand (a spring-damper around a wandering target), the
/// firmware's set-point jumping at random: through 50 ms each way + 5 ms jitter + 30 % loss,
/// W_k ≤ E(0) + Z_k at every period on the device's own samples (docs/haptics.md).
TEST_F(CouplingAtTheGateway, DelayedJitteredAndLostSetPointsKeepTheWorkWithinTheReservoir) {
  sim::WireCondition wire;
  wire.delay = 0.050;
  wire.jitter = 0.005;
  wire.loss = 0.3;
  device->setWire(wire, wire);
  std::mt19937_64 rng(21);
  auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  const MasterVector mass = (MasterVector() << 0.5, 0.5, 0.5, 0.002).finished();
  MasterVector y = MasterVector::Zero(), v = MasterVector::Zero(), target = MasterVector::Zero();
  MasterVector psi = MasterVector::Zero();
  double W = 0.0, spring = 0.0, damperDd = 0.0, worst = -1.0;
  MasterVector dyPrev = MasterVector::Zero();
  int modulated = 0;
  for (int k = 0; k < 8000; ++k) {
    if (uniform(0, 1) < 0.003) {
      for (int i = 0; i < 3; ++i) target[i] = uniform(-0.06, 0.06);
      target[3] = uniform(-0.6, 0.6);
    }
    if (uniform(0, 1) < 0.005) {
      for (int i = 0; i < 3; ++i) psi[i] = uniform(-0.08, 0.08);
      psi[3] = uniform(-0.8, 0.8);
    }
    const MasterVector yk = y;
    const MasterVector tau = period(yk, psi);
    const double Z = spring + (0.5 * dyPrev.dot(law.B_M.cwiseProduct(dyPrev)) + 0.5 * damperDd) / kT;
    worst = std::max(worst, W - (pspm.E_0 + Z));
    if (device->coupling() != nullptr && device->coupling()->active()) modulated += device->sample().psiBar != psi;
    const MasterVector k_h = (MasterVector() << 60.0, 60.0, 60.0, 0.6).finished();
    const MasterVector b_h = (MasterVector() << 2.0, 2.0, 2.0, 0.02).finished();
    const MasterVector hand = -k_h.cwiseProduct(y - target) - b_h.cwiseProduct(v);
    const MasterVector a = (tau + hand).cwiseQuotient(mass);
    y += v * kT + 0.5 * a * kT * kT;
    v += a * kT;
    const MasterVector dy = y - yk;
    W += tau.dot(dy);
    spring += 0.5 * dy.dot(law.K_M.cwiseProduct(dy));
    const MasterVector dd = dy - dyPrev;
    damperDd += dd.dot(law.B_M.cwiseProduct(dd));
    dyPrev = dy;
  }
  RecordProperty("worst_excess_J", std::to_string(worst));
  EXPECT_LE(worst, 1e-9);
  EXPECT_GT(modulated, 100) << "the reservoir must have acted";
  EXPECT_NEAR(static_cast<double>(device->downLine().lost()) / 8000.0, 0.3, 0.03);
  EXPECT_GT(driver->read().roundTripDelay, 0.100) << "the round trip the firmware measures holds both delays";
}

/// The firmware's end runs in the loop: the coupling-mode write allocates nothing; nor does the
/// gateway's rendering once its coupling is built (the first command), through its wire too.
TEST_F(CouplingAtTheGateway, TheCouplingModesWriteAndTheGatewaysRenderingDoNotAllocate) {
  const hal::HapticVector y = hal::HapticVector::Constant(0.01);
  for (int k = 0; k < 5; ++k) period(y, hal::HapticVector::Zero());
  ASSERT_NE(device->coupling(), nullptr);
  sim::WireCondition wire;
  wire.delay = 0.01;
  wire.loss = 0.2;
  device->setWire(wire, wire);
  test::NoAllocGuard guard;
  for (int k = 0; k < 300; ++k) period(y, hal::HapticVector::Constant(0.001 * (k % 50)));
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(device->counters().accepted, 100u);
}

}  // namespace
}  // namespace isc::drivers
