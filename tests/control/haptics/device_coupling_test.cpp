#include "control/haptics/device_coupling.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

constexpr double kT = 1e-3;

PspmParameters pspmParameters(double E_0 = 0.05) {
  PspmParameters p;  // the reservoir; K_M, B_M come from the coupling, T = kT
  p.E_0 = E_0;
  p.E_max = 0.5;
  return p;
}

/// A link one way: one datagram per tick, each late by delay + U[0, jitter] ticks, lost with
/// probability `loss`; the receiver keeps the newest that arrived (older ones are stale).
template <typename V>
class Link {
 public:
  Link(std::uint64_t seed, int delay, int jitter, double loss) : rng_(seed), delay_(delay), jitter_(jitter), loss_(loss) {}
  V pass(const V& sent, const V& initial) {
    if (k_ == 0) held_ = initial;
    Slot& s = ring_[k_ % kRing];
    s.value = sent;
    s.sent = k_;
    s.arrival = k_ + delay_ + (jitter_ > 0 ? std::uniform_int_distribution<int>(0, jitter_)(rng_) : 0);
    s.lost = std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < loss_;
    for (long i = k_; i > newest_ && k_ - i < static_cast<long>(kRing); --i) {
      const Slot& c = ring_[static_cast<std::size_t>(i) % kRing];
      if (c.lost || c.arrival > k_) continue;
      held_ = c.value;
      newest_ = i;
      break;
    }
    ++k_;
    return held_;
  }

 private:
  struct Slot {
    V value{};
    long sent = 0;
    long arrival = 0;
    bool lost = true;
  };
  static constexpr std::size_t kRing = 512;
  std::mt19937_64 rng_;
  int delay_, jitter_;
  double loss_;
  std::array<Slot, kRing> ring_{};
  long k_ = 0;
  long newest_ = -1;
  V held_{};
};

/// The device: four decoupled DOFs (ZOH force, exact integration) held by a hand, a
/// spring-damper around a wandering target plus noise; the set-point comes from a remote
/// side that jumps and is noisy, and it reaches the device through the link.
struct Bench {
  MasterVector mass = (MasterVector() << 0.5, 0.5, 0.5, 0.002).finished();
  MasterVector y = MasterVector::Zero(), v = MasterVector::Zero(), target = MasterVector::Zero();
  MasterVector level = MasterVector::Zero();
  std::mt19937_64 rng;
  explicit Bench(std::uint64_t seed) : rng(seed) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
  MasterVector hand() {
    if (uniform(0, 1) < 0.002) {
      for (int i = 0; i < 3; ++i) target[i] = uniform(-0.06, 0.06);
      target[3] = uniform(-0.6, 0.6);
    }
    const MasterVector k = (MasterVector() << 60.0, 60.0, 60.0, 0.6).finished();
    const MasterVector b = (MasterVector() << 2.0, 2.0, 2.0, 0.02).finished();
    std::normal_distribution<double> n(0.0, 1.0);
    MasterVector noise;
    for (int i = 0; i < 4; ++i) noise[i] = n(rng) * (i < 3 ? 3.0 : 0.03);
    return -k.cwiseProduct(y - target) - b.cwiseProduct(v) + noise;
  }
  MasterVector remoteSetPoint() {
    if (uniform(0, 1) < 0.004) {
      for (int i = 0; i < 3; ++i) level[i] = uniform(-0.08, 0.08);
      level[3] = uniform(-0.8, 0.8);
    }
    MasterVector s = level;
    std::normal_distribution<double> n(0.0, 0.004);
    for (int i = 0; i < 4; ++i) s[i] += n(rng);
    return s;
  }
  void step(const MasterVector& force) {
    const MasterVector a = force.cwiseQuotient(mass);
    y += v * kT + 0.5 * a * kT * kT;
    v += a * kT;
  }
};

struct Excess {
  double worst = -std::numeric_limits<double>::infinity();  // max over k of W_k − (E(0) + φ_0 + Z_k)
  int modulatedOrOff = 0;
};

/// Z_k of the PSPM tests: Σ ½ Δyᵀ K_M Δy + (½ Δy_kᵀ B_M Δy_k + ½ Σ Δ²yᵀ B_M Δ²y)/T, from the
/// device's own samples; the bound E(0) + φ(y_0, ψ̄_0) + Z_k, φ_0 = 0 (the spring starts at y).
struct Bound {
  MasterVector K = MasterCouplingParameters{}.K_M, B = MasterCouplingParameters{}.B_M;
  double W = 0.0, spring = 0.0, damperDd = 0.0;
  MasterVector dyPrev = MasterVector::Zero();
  double excess(double E0) const {
    return W - (E0 + spring + (0.5 * dyPrev.dot(B.cwiseProduct(dyPrev)) + 0.5 * damperDd) / kT);
  }
  void add(const MasterVector& tau, const MasterVector& dy) {
    W += tau.dot(dy);
    spring += 0.5 * dy.dot(K.cwiseProduct(dy));
    const MasterVector dd = dy - dyPrev;
    damperDd += dd.dot(B.cwiseProduct(dd));
    dyPrev = dy;
  }
};

/// The coupling at the device: the set-point crosses the link (delay, jitter, loss), forces
/// are switched off and on again at random (deadman, a firmware fault), the device renders
/// on its own samples.
Excess atTheDevice(std::uint64_t seed, int ticks, int delay, int jitter, double loss) {
  const PspmParameters pp = pspmParameters();
  DeviceCoupling device(MasterCouplingParameters{}, kT, pp);
  Bench bench(seed);
  Link<MasterVector> down(seed + 7, delay, jitter, loss);
  device.reset(bench.y);
  Bound b;
  Excess r;
  bool enabled = true;
  for (int k = 0; k < ticks; ++k) {
    if (bench.uniform(0, 1) < 0.0005) enabled = !enabled;
    const MasterVector psi = down.pass(bench.remoteSetPoint(), MasterVector::Zero());
    const MasterVector yk = bench.y;
    const MasterVector tau = device.step(yk, psi, enabled);
    r.worst = std::max(r.worst, b.excess(pp.E_0));
    r.modulatedOrOff += device.psiBar() != psi || !enabled;
    bench.step(tau + bench.hand());
    b.add(tau, bench.y - yk);
  }
  return r;
}

TEST(DeviceCoupling, TheWorkAtTheDeviceStaysWithinTheReservoirWhateverTheLinkDoesToTheSetPoint) {
  // Delays up to the scenario's largest (250 ms), jitter up to 50 ms, loss up to 50 %.
  const std::array<std::array<double, 3>, 6> links{{{0, 0, 0}, {50, 0, 0}, {100, 5, 0.2}, {124, 0, 0.5}, {250, 50, 0.5}, {0, 50, 0.5}}};
  for (const auto& l : links) {
    for (std::uint64_t seed : {11u, 12u}) {
      const Excess r = atTheDevice(seed, 60000, static_cast<int>(l[0]), static_cast<int>(l[1]), l[2]);
      EXPECT_LE(r.worst, 1e-9) << "delay " << l[0] << " ms, jitter " << l[1] << " ms, loss " << l[2] << ", seed " << seed;
      EXPECT_GT(r.modulatedOrOff, 1000) << "the reservoir (or the switch) must actually act in this run";
    }
  }
}

/// The same bench with the coupling computed on the far side of the link, as the firmware
/// does with coupling = "firmware": PSPM and τ from the positions that arrive, τ applied when
/// it arrives. The bound is the same; this run shows that it can fail.
double inTheFirmware(std::uint64_t seed, int ticks, int delay) {
  const PspmParameters pp = pspmParameters();
  PspmModulator pspm(MasterCouplingParameters{}, kT, pp);
  const MasterCoupling coupling{MasterCouplingParameters{}};
  Bench bench(seed);
  Link<MasterVector> up(seed + 3, delay, 0, 0.0), down(seed + 5, delay, 0, 0.0);
  pspm.reset(bench.y, bench.y, pp.E_0);
  MasterVector yPrev = bench.y;
  Bound b;
  double worst = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < ticks; ++k) {
    const MasterVector yk = bench.y;
    const MasterVector seen = up.pass(yk, yk);
    const MasterVector psiBar = pspm.update(seen, bench.remoteSetPoint());
    const MasterVector sent = coupling.force(seen, (seen - yPrev) / kT, psiBar);
    yPrev = seen;
    const MasterVector tau = down.pass(sent, MasterVector::Zero());
    worst = std::max(worst, b.excess(pp.E_0));
    bench.step(tau + bench.hand());
    b.add(tau, bench.y - yk);
  }
  return worst;
}

TEST(DeviceCoupling, ComputedBeyondTheLinkTheSameBoundFailsAtTheIssuesDelays) {
  // Issue #20's observation, on this bench: 40 ms each way (the 80 ms of its table as a round trip).
  const double worst = inTheFirmware(11u, 60000, 40);
  RecordProperty("worst_excess_J", std::to_string(worst));
  EXPECT_GT(worst, 0.05);
  EXPECT_LE(inTheFirmware(11u, 60000, 0), 1e-9) << "without delay the two are the same law";
}

TEST(DeviceCoupling, WithoutDelayItIsTheFirmwaresLawBitForBit) {
  // ControllerOutputs' τ (SharedController::haptics) and the device's, fed the same samples.
  const PspmParameters pp = pspmParameters();
  DeviceCoupling device(MasterCouplingParameters{}, kT, pp);
  PspmModulator pspm(MasterCouplingParameters{}, kT, pp);
  const MasterCoupling coupling{MasterCouplingParameters{}};
  Bench bench(5);
  device.reset(bench.y);
  pspm.reset(bench.y, MasterVector::Zero(), pp.E_0);
  MasterVector yPrev = bench.y;
  for (int k = 0; k < 20000; ++k) {
    const MasterVector psi = bench.remoteSetPoint();
    const MasterVector yk = bench.y;
    const MasterVector& psiBar = pspm.update(yk, psi);
    const MasterVector expected = coupling.force(yk, (yk - yPrev) / kT, psiBar);
    yPrev = yk;
    const MasterVector got = device.step(yk, psi, true);
    ASSERT_EQ(got, expected) << "tick " << k;
    ASSERT_EQ(device.reservoir(), pspm.reservoir()) << "tick " << k;
    bench.step(got + bench.hand());
  }
}

TEST(DeviceCoupling, DisabledItAppliesNothingAndReconnectsWithoutStoredEnergy) {
  DeviceCoupling device(MasterCouplingParameters{}, kT, pspmParameters(0.0));
  const MasterVector y = MasterVector::Constant(0.01);
  device.reset(y);
  EXPECT_EQ(device.step(y, MasterVector::Constant(0.05), false), MasterVector::Zero());
  EXPECT_FALSE(device.active());
  // An empty reservoir and a handle at rest: reconnected at ψ̄ = y, a far set-point gives nothing.
  EXPECT_EQ(device.step(y, MasterVector::Constant(0.05), true), MasterVector::Zero());
  EXPECT_EQ(device.psiBar(), y);
  EXPECT_TRUE(device.active());
  // Moving, with the set-point brought to the handle: the damper acts on the backward
  // difference from the reconnection; PSPM harvests what it dissipates, D = Δyᵀ B_M Δy / T, and
  // takes back what the spring had stored as the handle moved away from ψ̄, φ(y2, y).
  const MasterVector y2 = y + MasterVector::Constant(0.001);
  const MasterVector tau = device.step(y2, y2, true);
  const MasterVector dy = y2 - y;
  const double D = dy.dot(MasterCouplingParameters{}.B_M.cwiseProduct(dy)) / kT;
  EXPECT_NEAR(device.reservoir(), D + device.pspm().springEnergy(y2, y), 1e-15);
  for (int i = 0; i < kMasterDofs; ++i) EXPECT_LT(tau[i], 0.0) << i;  // damping opposes the motion
  const double E = device.reservoir();
  device.step(y2 + MasterVector::Constant(0.01), MasterVector::Constant(0.05), false);
  EXPECT_EQ(device.reservoir(), E) << "switching off neither spends nor refills the reservoir";
  // Reconnected after the handle moved while off: nothing harvested for the motion while off.
  const MasterVector y3 = y2 + MasterVector::Constant(0.01);
  device.step(y3, y3, true);
  EXPECT_EQ(device.reservoir(), E);
  EXPECT_EQ(device.psiBar(), y3);
}

TEST(DeviceCoupling, NonFiniteSamplesOrSetPointsApplyNoForce) {
  DeviceCoupling device(MasterCouplingParameters{}, kT, pspmParameters());
  device.reset(MasterVector::Zero());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(device.step(MasterVector::Constant(nan), MasterVector::Zero(), true), MasterVector::Zero());
  EXPECT_EQ(device.step(MasterVector::Zero(), MasterVector::Constant(nan), true), MasterVector::Zero());
  EXPECT_TRUE(device.force().allFinite());
}

TEST(DeviceCoupling, ItsPspmRunsOnTheCouplingsSpringAndDamperAtTheDevicePeriod) {
  MasterCouplingParameters mc;
  mc.K_M[0] *= 2.0;
  mc.B_M[3] *= 3.0;
  const DeviceCoupling device(mc, 5e-4, pspmParameters());
  EXPECT_EQ(device.pspm().stiffness(), mc.K_M);
  EXPECT_EQ(device.pspm().damping(), mc.B_M);
  EXPECT_EQ(device.pspm().period(), 5e-4);
  EXPECT_THROW(DeviceCoupling(mc, 0.0, pspmParameters()), std::invalid_argument);
}

TEST(DeviceCoupling, StepDoesNotAllocate) {
  DeviceCoupling device(MasterCouplingParameters{}, kT, pspmParameters());
  device.reset(MasterVector::Zero());
  const test::NoAllocGuard guard;
  for (int k = 0; k < 100; ++k) (void)device.step(MasterVector::Constant(1e-4 * k), MasterVector::Constant(0.05), k % 7 != 0);
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace isc
