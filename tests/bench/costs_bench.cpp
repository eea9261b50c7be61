// H = H_JL + H_S + H_C with gradients (eq. 18 plus collisions) in the 12-pair work
// cell of tests/control/costs/test_scene.hpp: the unit the corrector evaluates S times per pass.
#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include "control/costs/cost_sum.hpp"
#include "tests/support/test_scene.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

struct Fixture {
  ViperModel model = test::viper850();
  ConstraintCost cost{model.limits(), test::workCell(), test::workCellParameters()};
  LinkFrames camera;
  Fixture() { linkFrames(model, (JointVector() << 0.2, -1.2, 2.2, 0.0, 0.6, 0.0).finished(), camera); }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

// One configuration near the table with several pairs inside d_safe, no penetration.
const JointVector kQ = (JointVector() << 0.1, -0.5, 2.4, 0.3, 0.9, 0.2).finished();

void BM_CostsAll(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    CostBreakdown b = f.cost.evaluate(f.model, kQ, f.camera);
    benchmark::DoNotOptimize(b);
  }
  const CostBreakdown b = f.cost.evaluate(f.model, kQ, f.camera);
  state.counters["pairs"] = f.cost.collisionCost().pairCount();
  state.counters["H_C"] = b.H_C;
}
BENCHMARK(BM_CostsAll);

// Near the wrist singularity (H_S and its gradient active) and closer to the table: the
// expensive branches of every term at once.
void BM_CostsAllNearSingularity(benchmark::State& state) {
  const Fixture& f = fixture();
  JointVector q = kQ;
  q[1] = -0.3;
  q[4] = 0.02;
  for (auto _ : state) {
    CostBreakdown b = f.cost.evaluate(f.model, q, f.camera);
    benchmark::DoNotOptimize(b);
  }
  const CostBreakdown b = f.cost.evaluate(f.model, q, f.camera);
  state.counters["H_S"] = b.H_S;
  state.counters["H_C"] = b.H_C;
}
BENCHMARK(BM_CostsAllNearSingularity);

// The same over 256 seeded random configurations (mixes GJK iteration counts, MPR cases).
void BM_CostsAllRandom(benchmark::State& state) {
  const Fixture& f = fixture();
  static const std::array<JointVector, 256> qs = [&f] {
    std::array<JointVector, 256> v;
    std::mt19937_64 rng(2025);
    const JointLimits& l = f.model.limits();
    for (auto& q : v) {
      for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(0.7 * l.lower[i], 0.7 * l.upper[i])(rng);
    }
    return v;
  }();
  std::size_t i = 0;
  for (auto _ : state) {
    CostBreakdown b = f.cost.evaluate(f.model, qs[i++ & 255u], f.camera);
    benchmark::DoNotOptimize(b);
  }
}
BENCHMARK(BM_CostsAllRandom);

void BM_CostsCollisionOnly(benchmark::State& state) {
  const Fixture& f = fixture();
  LinkFrames frames;
  linkFrames(f.model, kQ, frames);
  for (auto _ : state) {
    CostValue c = f.cost.collisionCost().evaluate(frames, f.camera);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_CostsCollisionOnly);

}  // namespace
}  // namespace isc
