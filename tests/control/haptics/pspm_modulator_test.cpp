#include "control/haptics/pspm_modulator.hpp"

#include <gtest/gtest.h>

#include <array>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "control/haptics/master_coupling.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

constexpr double kT = 1e-3;

PspmParameters pspmParameters(double E_0 = 0.1, double E_max = 0.5) {
  PspmParameters p;  // the reservoir; K_M, B_M come from the coupling, T = kT
  p.E_0 = E_0;
  p.E_max = E_max;
  return p;
}

/// ψ(k) as the master receives it: a slave-side set-position with large jumps and
/// noise, sent through a channel with random delay (0–80 ticks) and 20 % loss; on a
/// lost or not-yet-arrived update the last received value is held.
class SetPositionChannel {
 public:
  explicit SetPositionChannel(std::uint64_t seed) : rng_(seed) {}
  MasterVector next() {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (u(rng_) < 0.004) {  // a jump every ~250 ms, up to 8 cm / 0.8 rad
      for (int i = 0; i < 3; ++i) level_[i] = std::uniform_real_distribution<double>(-0.08, 0.08)(rng_);
      level_[3] = std::uniform_real_distribution<double>(-0.8, 0.8)(rng_);
    }
    MasterVector sent = level_;
    std::normal_distribution<double> noise(0.0, 0.004);
    for (int i = 0; i < 4; ++i) sent[i] += noise(rng_);
    history_[k_ % kHistory] = sent;
    const auto delay = static_cast<std::size_t>(std::uniform_int_distribution<int>(0, 80)(rng_));
    if (u(rng_) >= 0.2 && k_ >= delay) held_ = history_[(k_ - delay) % kHistory];
    ++k_;
    return held_;
  }

 private:
  static constexpr std::size_t kHistory = 128;
  std::mt19937_64 rng_;
  MasterVector level_ = MasterVector::Zero();
  MasterVector held_ = MasterVector::Zero();
  std::array<MasterVector, kHistory> history_{};
  std::size_t k_ = 0;
};

/// Four decoupled handle DOFs (kg ×3, kg·m²) under the coupling force, held for a tick
/// (zero-order hold), and a human hand: a spring-damper around a wandering target
/// plus noise. Constant force over a tick is integrated exactly.
struct Simulation {
  MasterVector mass = (MasterVector() << 0.5, 0.5, 0.5, 0.002).finished();
  MasterVector y = MasterVector::Zero();
  MasterVector v = MasterVector::Zero();
  std::mt19937_64 rng;
  MasterVector hand_target = MasterVector::Zero();

  explicit Simulation(std::uint64_t seed) : rng(seed) {}
  MasterVector humanForce() {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (u(rng) < 0.002) {
      for (int i = 0; i < 3; ++i) hand_target[i] = std::uniform_real_distribution<double>(-0.06, 0.06)(rng);
      hand_target[3] = std::uniform_real_distribution<double>(-0.6, 0.6)(rng);
    }
    const MasterVector k_h = (MasterVector() << 60.0, 60.0, 60.0, 0.6).finished();
    const MasterVector b_h = (MasterVector() << 2.0, 2.0, 2.0, 0.02).finished();
    std::normal_distribution<double> n(0.0, 1.0);
    MasterVector noise;
    for (int i = 0; i < 4; ++i) noise[i] = n(rng) * (i < 3 ? 3.0 : 0.03);
    return -k_h.cwiseProduct(y - hand_target) - b_h.cwiseProduct(v) + noise;
  }
  void step(const MasterVector& force) {
    const MasterVector a = force.cwiseQuotient(mass);
    y += v * kT + 0.5 * a * kT * kT;
    v += a * kT;
  }
};

struct PassivityRun {
  double worst_excess = -std::numeric_limits<double>::infinity();  // max over k of W − bound (J)
  double zoh_total = 0.0;       // Z_N at the end (J)
  double harvested_total = 0.0; // Σ D (J)
  double E_min = std::numeric_limits<double>::infinity();
  double E_max = 0.0;
  int saturated = 0;
  int modulated = 0;
};

// W = Σ τ_k·(y_{k+1} − y_k) against E(0) + φ(y_0, ψ̄_0) + Z_k. Z_k is what a zero-order
// hold adds to the continuous-time bound, exactly: the sampled spring's ½ Δyᵀ K_M Δy per tick,
// and the backward-difference damper's (1/T)[½ Δy_kᵀ B_M Δy_k + ½ Σ Δ²yᵀ B_M Δ²y] (the damper
// −B_M ẏ only removes energy in continuous time; sampled, it acts on last tick's velocity,
// and PSPM harvests Δyᵀ B_M Δy / T per tick). Both terms are O(T) relative to the harvested
// dissipation (K_M T / 2B_M = 1.5 % here); everything else must come from the reservoir.
PassivityRun runPassivity(std::uint64_t seed, int ticks, bool modulate) {
  const PspmParameters pp = pspmParameters();
  PspmModulator pspm(MasterCouplingParameters{}, kT, pp);
  const MasterCoupling coupling(MasterCouplingParameters{});
  SetPositionChannel channel(seed);
  Simulation sim(seed + 1);
  pspm.reset(sim.y, MasterVector::Zero(), pp.E_0);
  const double bound0 = pp.E_0 + pspm.springEnergy(sim.y, MasterVector::Zero());
  PassivityRun r;
  double W = 0.0, spring_zoh = 0.0, damper_dd = 0.0;
  MasterVector y_prev = sim.y, dy_prev = MasterVector::Zero();
  const MasterVector& B = pspm.damping();
  for (int k = 0; k < ticks; ++k) {
    const MasterVector psi = channel.next();
    const MasterVector y_k = sim.y;
    const MasterVector psi_bar = modulate ? pspm.update(y_k, psi) : psi;
    if (modulate) {
      r.harvested_total += pspm.lastHarvest();
      r.E_min = std::min(r.E_min, pspm.reservoir());
      r.E_max = std::max(r.E_max, pspm.reservoir());
      r.modulated += psi_bar != psi;
    }
    // The bound at tick k, with PSPM's step k done (it pays for ψ̄(k)).
    const MasterVector dy = y_k - y_prev;
    const double Z = spring_zoh + (0.5 * dy.dot(B.cwiseProduct(dy)) + 0.5 * damper_dd) / kT;
    r.worst_excess = std::max(r.worst_excess, W - (bound0 + Z));
    r.zoh_total = Z;
    const MasterVector tau = coupling.force(y_k, dy / kT, psi_bar);
    const MasterVector unsaturated = -coupling.parameters().B_M.cwiseProduct(dy / kT) -
                                     coupling.parameters().K_M.cwiseProduct(y_k - psi_bar);
    r.saturated += tau != unsaturated;
    sim.step(tau + sim.humanForce());
    const MasterVector dy_next = sim.y - y_k;
    W += tau.dot(dy_next);
    spring_zoh += 0.5 * dy_next.dot(pspm.stiffness().cwiseProduct(dy_next));
    const MasterVector ddy = dy_next - dy;
    damper_dd += ddy.dot(B.cwiseProduct(ddy));
    y_prev = y_k;
    dy_prev = dy;
  }
  return r;
}

TEST(PspmModulator, ControllerWorkNeverExceedsTheInitialEnergyOverLongRandomRuns) {
  for (std::uint64_t seed : {601u, 602u, 603u}) {
    const PassivityRun r = runPassivity(seed, 150000, true);
    RecordProperty("worst_excess_J_seed" + std::to_string(seed), std::to_string(r.worst_excess));
    RecordProperty("zoh_J_seed" + std::to_string(seed), std::to_string(r.zoh_total));
    RecordProperty("harvested_J_seed" + std::to_string(seed), std::to_string(r.harvested_total));
    RecordProperty("modulated_ticks_seed" + std::to_string(seed), std::to_string(r.modulated));
    // 1e-9 J: rounding of ~1e5 energy increments of O(1e-3 J) each.
    EXPECT_LE(r.worst_excess, 1e-9) << "seed " << seed;
    EXPECT_EQ(r.saturated, 0) << "the bound covers the unsaturated law; keep this run inside the limits";
    EXPECT_GT(r.modulated, 1000) << "the reservoir must actually limit ψ̄ in this run";
    EXPECT_LT(r.zoh_total, 0.05 * r.harvested_total);
    EXPECT_GE(r.E_min, 0.0);
    EXPECT_LE(r.E_max, 0.5);
  }
}

TEST(PspmModulator, WithoutModulationTheSameRunsViolateTheBound) {
  // The check above can fail: feeding ψ straight to eq. (17) injects energy at every jump.
  const PassivityRun r = runPassivity(601u, 150000, false);
  RecordProperty("worst_excess_J", std::to_string(r.worst_excess));
  EXPECT_GT(r.worst_excess, 0.1);
}

TEST(PspmModulator, PassesPsiThroughUnchangedWhenTheReservoirAllows) {
  PspmModulator pspm(MasterCouplingParameters{}, kT, pspmParameters(100.0, 100.0));
  SetPositionChannel channel(610);
  Simulation sim(611);
  pspm.reset(sim.y, MasterVector::Zero(), 100.0);
  for (int k = 0; k < 20000; ++k) {
    const MasterVector psi = channel.next();
    const MasterVector psi_bar = pspm.update(sim.y, psi);
    ASSERT_TRUE(psi_bar == psi) << "tick " << k;  // exactly, not approximately
    sim.step(MasterCoupling(MasterCouplingParameters{}).force(sim.y, sim.v, psi_bar) + sim.humanForce());
  }
}

TEST(PspmModulator, ForAScalarStiffnessItIsTheProjectionOntoTheEnergyBall) {
  // Notes: for K_M = k I, ψ̄ is ψ projected onto the ball around y of radius
  // r = sqrt(2 (φ(y, ψ̄(k−1)) + E(k−1) + D(k−1)) / k).
  MasterCouplingParameters mc;
  mc.K_M.setConstant(200.0);
  mc.B_M.setConstant(4.0);
  PspmModulator pspm(mc, kT, pspmParameters(0.02, 0.5));
  std::mt19937_64 rng(620);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  MasterVector y = MasterVector::Zero(), psi_bar_prev = MasterVector::Zero();
  double E = 0.02;
  int projected = 0;
  pspm.reset(y, psi_bar_prev, E);
  for (int k = 0; k < 5000; ++k) {
    MasterVector y_k, psi;
    for (int i = 0; i < 4; ++i) {
      y_k[i] = y[i] + 0.01 * u(rng);
      psi[i] = u(rng);
    }
    const MasterVector dy = y_k - y;
    const double D = dy.dot(mc.B_M.cwiseProduct(dy)) / kT;
    const double budget = 0.5 * 200.0 * (y_k - psi_bar_prev).squaredNorm() + E + D;
    const double r = std::sqrt(2.0 * budget / 200.0);
    const MasterVector e = psi - y_k;
    const MasterVector expected = e.norm() <= r ? psi : MasterVector(y_k + e * (r / e.norm()));
    const MasterVector got = pspm.update(y_k, psi);
    EXPECT_LE((got - expected).norm(), 1e-9) << "tick " << k;
    projected += e.norm() > r;
    E = std::min(0.5, std::max(0.0, budget - 0.5 * 200.0 * (y_k - expected).squaredNorm()));
    EXPECT_NEAR(pspm.reservoir(), E, 1e-9);
    y = y_k;
    psi_bar_prev = got;
  }
  EXPECT_GT(projected, 1000);
}

TEST(PspmModulator, DiagonalStiffnessGivesTheConstrainedNearestPoint) {
  // KKT of argmin ‖a − ψ‖ s.t. φ(y, a) <= c: a on the boundary, and a − ψ parallel to −K (a − y).
  PspmModulator pspm(MasterCouplingParameters{}, kT, pspmParameters(0.0, 0.5));
  std::mt19937_64 rng(630);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  pspm.reset(MasterVector::Zero(), MasterVector::Zero(), 0.01);
  MasterVector y = MasterVector::Zero();
  for (int k = 0; k < 2000; ++k) {
    MasterVector psi;
    for (int i = 0; i < 4; ++i) psi[i] = u(rng);
    const MasterVector prev = pspm.psiBar();
    const double c = pspm.springEnergy(y, prev) + pspm.reservoir();  // y does not move: D = 0
    const MasterVector a = pspm.update(y, psi);
    if (a == psi) continue;
    EXPECT_NEAR(pspm.springEnergy(y, a), c, 1e-9 * (1.0 + c));
    const MasterVector g = pspm.stiffness().cwiseProduct(a - y);
    const MasterVector d = psi - a;
    EXPECT_NEAR(std::fabs(d.dot(g)), d.norm() * g.norm(), 1e-9 * (1.0 + d.norm() * g.norm()));
    EXPECT_GE(d.dot(g), 0.0);
  }
}

TEST(PspmModulator, NonFiniteInputsAreHeldNotPropagated) {
  PspmModulator pspm(MasterCouplingParameters{}, kT, pspmParameters());
  pspm.reset(MasterVector::Zero(), MasterVector::Zero(), 0.1);
  const MasterVector first = pspm.update(MasterVector::Constant(0.001), MasterVector::Constant(0.01));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const MasterVector held = pspm.update(MasterVector::Constant(0.001), MasterVector::Constant(nan));
  EXPECT_TRUE(held == first);
  const double E = pspm.reservoir();
  const MasterVector same = pspm.update(MasterVector::Constant(nan), MasterVector::Constant(0.02));
  EXPECT_TRUE(same == first);
  EXPECT_EQ(pspm.reservoir(), E);
  EXPECT_TRUE(std::isfinite(pspm.reservoir()));
}

TEST(PspmModulator, RejectsBadParametersByName) {
  PspmParameters p = pspmParameters();
  p.E_0 = 1.0;  // above E_max
  try {
    PspmModulator m(MasterCouplingParameters{}, kT, p);
    FAIL() << "accepted E_0 > E_max";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("initial_energy_j"), std::string::npos);
  }
  try {
    PspmModulator m(MasterCouplingParameters{}, 0.0, pspmParameters());
    FAIL() << "accepted T = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("period"), std::string::npos);
  }
}

TEST(PspmModulator, TakesItsSpringDamperAndPeriodFromTheCouplingAndTheLoop) {
  // GIVEN a coupling whose K_M, B_M are not the defaults, sampled at 4 kHz
  MasterCouplingParameters mc;
  mc.K_M << 310.0, 220.0, 130.0, 2.5;
  mc.B_M << 7.0, 6.0, 3.0, 0.08;
  const double T = 2.5e-4;
  const PspmModulator pspm(mc, T, pspmParameters());
  // THEN the modulator's energy budget uses exactly those
  EXPECT_EQ(pspm.stiffness(), mc.K_M);
  EXPECT_EQ(pspm.damping(), mc.B_M);
  EXPECT_EQ(pspm.period(), T);
  const MasterVector e = MasterVector::Constant(0.01);
  EXPECT_DOUBLE_EQ(pspm.springEnergy(e, MasterVector::Zero()), 0.5 * e.dot(mc.K_M.cwiseProduct(e)));
}

TEST(PspmModulator, UpdateDoesNotAllocate) {
  PspmModulator pspm(MasterCouplingParameters{}, kT, pspmParameters(0.0, 0.5));
  pspm.reset(MasterVector::Zero(), MasterVector::Zero(), 0.0);
  test::NoAllocGuard guard;
  const MasterVector a = pspm.update(MasterVector::Constant(0.01), MasterVector::Constant(0.5));  // modulated
  const MasterVector b = pspm.update(MasterVector::Constant(0.01), MasterVector::Constant(0.01));
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_TRUE(a.allFinite() && b.allFinite());
}

}  // namespace
}  // namespace isc
