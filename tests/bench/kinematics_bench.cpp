// Viper kinematics over a fixed set of seeded random configurations.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "control/robot/manipulability.hpp"
#include "control/robot/viper_ik.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

constexpr std::size_t kSamples = 256;  // power of two: the index wraps with a mask

const ViperModel& model() {
  static const ViperModel m = test::viper850();
  return m;
}

const std::vector<JointVector>& configurations() {
  static const std::vector<JointVector> qs = [] {
    std::mt19937_64 rng(2024);
    std::vector<JointVector> v(kSamples);
    const JointLimits& lim = model().limits();
    for (auto& q : v) {
      for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(lim.lower[i], lim.upper[i])(rng);
    }
    return v;
  }();
  return qs;
}

void BM_ViperFk(benchmark::State& state) {
  const auto& qs = configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    Pose T = flangePose(model(), qs[i++ & (kSamples - 1)]);
    benchmark::DoNotOptimize(T);
  }
}
BENCHMARK(BM_ViperFk);

void BM_ViperJacobian(benchmark::State& state) {
  const auto& qs = configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    Mat6 J = flangeJacobian(model(), qs[i++ & (kSamples - 1)]);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_ViperJacobian);

void BM_ViperIk(benchmark::State& state) {
  const auto& qs = configurations();
  std::vector<Pose> poses;
  std::vector<JointVector> seeds;
  for (const auto& q : qs) {
    poses.push_back(flangePose(model(), q));
    seeds.push_back(q + JointVector::Constant(0.05));
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & (kSamples - 1);
    JointVector out;
    IkStatus s = solveIkNearest(model(), poses[k], seeds[k], out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_ViperIk);

void BM_ViperManipulabilityGradient(benchmark::State& state) {
  const auto& qs = configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    Manipulability m = manipulability(model(), qs[i++ & (kSamples - 1)]);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_ViperManipulabilityGradient);

}  // namespace
}  // namespace isc
