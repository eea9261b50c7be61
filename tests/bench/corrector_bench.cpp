// One full corrector pass: 10 control points, S = 64 samples, H_JL + H_S (+ H_C with 12
// collision pairs), plus the force cue and one PSPM update, as in the tick.
#include <benchmark/benchmark.h>

#include "control/corrector/force_cue.hpp"
#include "control/haptics/master_coupling.hpp"
#include "control/haptics/pspm_modulator.hpp"
#include "tests/support/corrector_fixture.hpp"
#include "tests/support/test_scene.hpp"

namespace isc {
namespace {

/// The 12-pair work cell of the cost tests (tests/control/costs/test_scene.hpp), with a
/// safety distance large enough that every pair is evaluated exactly at every sample.
void addCellGeometry(test::CorrectorCell& cell) {
  cell.scene = test::workCell();
  const CostParameters p = test::workCellParameters();
  cell.costParams.collision = p.collision;
  cell.costParams.collision.d_safe = 0.5;
}

void runPass(benchmark::State& state, bool collisions) {
  test::CorrectorCell cell;
  cell.costParams.joint_limits.q_th = JointVector::Constant(1.0);  // every sample inside a band
  cell.costParams.singularity.epsilon = 0.05;                      // and the singularity barrier
  if (collisions) addCellGeometry(cell);
  auto cost = cell.cost();
  if (collisions && cost->collisionCost().pairCount() != 12) {
    state.SkipWithError("expected 12 collision pairs");
    return;
  }
  Corrector corrector(cell.arm, *cost, cell.correctorParams);
  const Trajectory t = cell.initial();
  PspmModulator pspm{MasterCouplingParameters{}, 1e-3, PspmParameters{}};
  MasterCoupling coupling{MasterCouplingParameters{}};
  const MasterVector y = MasterVector::Constant(0.01);
  for (auto _ : state) {
    const CorrectionResult& r = corrector.fullPass(t, 0.0, cell.baseToObject, cell.q0, cell.cameraFrames);
    const ForceCue cue = forceCue(t, cell.trajectoryParams.operatorGains, r.twist, r.firstMovable, ForceCueParameters{});
    const MasterVector& psiBar = pspm.update(y, coupling.setPosition(cue.f));
    MasterVector tau = coupling.force(y, MasterVector::Zero(), psiBar);
    benchmark::DoNotOptimize(tau);
  }
}

void BM_CorrectorPass(benchmark::State& state) { runPass(state, true); }
BENCHMARK(BM_CorrectorPass)->Unit(benchmark::kMicrosecond);

void BM_CorrectorPassNoCollision(benchmark::State& state) { runPass(state, false); }
BENCHMARK(BM_CorrectorPassNoCollision)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace isc
