// Trajectory::sample over the corrector's S = kMaxSamples samples of the remaining trajectory:
// γ, η, the basis weights ∂γ/∂x_i and the four ∂η/∂δθ_i blocks per sample (the per-tick load).
#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include "control/math/so3.hpp"
#include "control/trajectory/sampling.hpp"
#include "control/trajectory/trajectory.hpp"

namespace isc {
namespace {

Trajectory benchTrajectory() {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> d(-0.5, 0.5);
  constexpr int kCount = 10;
  std::array<Vec3, kCount> x;
  std::array<Quat, kCount> p;
  p[0] = Quat::Identity();
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Vec3(d(rng), d(rng), d(rng));
    if (i > 0) p[i] = p[i - 1] * so3Exp(Vec3(d(rng), d(rng), d(rng)));
  }
  Trajectory t(kCount);
  t.setControlPoints(x, p);
  return t;
}

void BM_TrajectorySample64(benchmark::State& state) {
  const Trajectory trajectory = benchTrajectory();
  SampleGrid grid;
  uniformSamples(0.0, kMaxSamples, grid);
  std::array<TrajectorySample, kMaxSamples> samples;
  for (auto _ : state) {
    for (std::size_t s = 0; s < kMaxSamples; ++s) trajectory.sample(grid.u[s], samples[s]);
    benchmark::DoNotOptimize(samples.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_TrajectorySample64)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace isc
