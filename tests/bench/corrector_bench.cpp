// One full corrector pass: 10 control points, S = 64 samples, H_JL + H_S (+ H_C with 12
// collision pairs), plus the force cue and one PSPM update, as in the tick.
#include <benchmark/benchmark.h>

#include "control/corrector/force_cue.hpp"
#include "control/haptics/master_coupling.hpp"
#include "control/haptics/pspm_modulator.hpp"
#include "tests/control/corrector/corrector_fixture.hpp"

namespace isc {
namespace {

/// Gripper-arm link capsules, a gripper box, table, two containers, a wall and the camera
/// arm's links: 12 pairs that can collide (checked below).
void addCellGeometry(test::CorrectorCell& cell) {
  using O = ShapeOwner;
  CollisionScene& s = cell.scene;
  s.add(CollisionShape::capsule(O::kGripperArm, 2, Vec3(0, 0, 0), Vec3(-0.365, 0, 0), 0.06));
  s.add(CollisionShape::capsule(O::kGripperArm, 4, Vec3(0, 0, 0), Vec3(0, -0.3, 0), 0.05));
  Pose g;
  g.p = Vec3(0, 0, 0.05);
  s.add(CollisionShape::box(O::kGripperArm, 7, g, Vec3(0.04, 0.06, 0.05)));
  Pose table;
  table.p = Vec3(0.5, 0.0, -0.05);
  s.add(CollisionShape::box(O::kWorld, 0, table, Vec3(0.6, 0.8, 0.03)));
  Pose bin;
  bin.p = Vec3(0.45, -0.35, 0.1);
  s.add(CollisionShape::box(O::kWorld, 0, bin, Vec3(0.12, 0.12, 0.1)));
  bin.p = Vec3(0.45, 0.40, 0.1);
  s.add(CollisionShape::box(O::kWorld, 0, bin, Vec3(0.12, 0.12, 0.1)));
  s.add(CollisionShape::capsule(O::kCameraArm, 4, Vec3(0, 0, 0), Vec3(0, -0.3, 0), 0.05));
  cell.costParams.collision.base_T_camera_base.p = Vec3(0.0, 0.9, 0.0);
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
  PspmModulator pspm{PspmParameters{}};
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
