#include "control/corrector/force_cue.hpp"

#include <gtest/gtest.h>

#include "control/trajectory/trajectory_editor.hpp"
#include "tests/support/corrector_fixture.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

using test::CorrectorCell;

TEST(ForceCue, ZeroWhenTheCorrectionIsZero) {
  CorrectorCell cell;
  const Trajectory t = cell.initial();
  const ControlPointTwists none{};
  const ForceCue cue = forceCue(t, cell.trajectoryParams.operatorGains, none, 1, ForceCueParameters{});
  EXPECT_EQ(cue.f, Vec3::Zero());
}

TEST(ForceCue, RecoversTheOperatorCommandThatWouldProduceTheCorrection) {
  // Π made by the operator mapping itself: Q†Π must give back that λ.
  CorrectorCell cell;
  const Trajectory t = cell.initial();
  const Vec3 lambda(0.3, -0.2, 0.1);
  ControlPointTwists pi{};
  for (int i = 1; i < t.controlPointCount(); ++i) {
    pi[static_cast<std::size_t>(i)] = operatorTwist(t.position().controlPoint(i),
                                                    cell.trajectoryParams.operatorGains[static_cast<std::size_t>(i)], lambda);
  }
  ForceCueParameters p;
  p.K_tau = Vec3(2.0, 3.0, 4.0);
  const ForceCue cue = forceCue(t, cell.trajectoryParams.operatorGains, pi, 1, p);
  EXPECT_LT((cue.lambdaA - lambda).norm(), 1e-5);
  EXPECT_NEAR(cue.f.x(), 2.0 * lambda.x(), 1e-4);
  EXPECT_NEAR(cue.f.z(), 4.0 * lambda.z(), 1e-4);
}

// The paper's phases 1 and 2 (Sect. IV-A): the operator pushes the trajectory with λ_2
// (or λ_1) until a joint limit is reached; the cue must push back along that direction.
TEST(ForceCue, OpposesAnOperatorCommandThatPushesTheTrajectoryIntoAJointLimit) {
  for (int axis = 0; axis < 2; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      CorrectorCell cell;
      cell.costParams.joint_limits.q_th = JointVector::Constant(0.25);
      auto corrector = cell.corrector();
      Trajectory t = cell.initial();
      const TrajectoryEditor editor(cell.trajectoryParams);
      Vec3 lambda = Vec3::Zero();
      lambda[axis] = sign * 0.5;
      const ControlPointTwists none{};
      // Push until the trajectory's cost switches on.
      double H = 0.0;
      int k = 0;
      for (; k < 20000 && H <= 1e-6; ++k) {
        editor.apply(t, 0.0, lambda, none, 1e-3);
        if (k % 50 == 0) H = corrector->fullPass(t, 0.0, cell.baseToObject, cell.q0, cell.cameraFrames).integratedCost;
      }
      ASSERT_GT(H, 1e-6) << "axis " << axis << " sign " << sign << ": no constraint reached";
      const CorrectionResult& r = corrector->fullPass(t, 0.0, cell.baseToObject, cell.q0, cell.cameraFrames);
      const ForceCue cue = forceCue(t, cell.trajectoryParams.operatorGains, r.twist, r.firstMovable, ForceCueParameters{});
      EXPECT_LT(cue.f.dot(lambda), 0.0) << "axis " << axis << " sign " << sign << " f = " << cue.f.transpose();
    }
  }
}

TEST(ForceCue, DoesNotAllocate) {
  CorrectorCell cell;
  const Trajectory t = cell.initial();
  ControlPointTwists pi{};
  pi[5].linear = Vec3(0.01, 0.0, 0.0);
  test::NoAllocGuard guard;
  const ForceCue cue = forceCue(t, cell.trajectoryParams.operatorGains, pi, 1, ForceCueParameters{});
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_NE(cue.f, Vec3::Zero());
}

}  // namespace
}  // namespace isc
