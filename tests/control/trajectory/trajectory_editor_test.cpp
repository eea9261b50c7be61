#include "control/trajectory/trajectory_editor.hpp"

#include <gtest/gtest.h>

#include <random>

#include "control/math/so3.hpp"
#include "tests/support/random_trajectory.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

TrajectoryParameters parameters(int count) {
  TrajectoryParameters p;
  p.controlPointCount = count;
  p.operatorGains = TrajectoryParameters::linearGains(count);
  return p;
}

ControlPointTwists randomCorrections(std::mt19937_64& rng, double size) {
  ControlPointTwists a;
  for (ControlPointTwist& t : a) {
    t.linear = test::randomVector(rng, size);
    t.angular = test::randomVector(rng, size);
  }
  return a;
}

Trajectory pushedAway(std::mt19937_64& rng, int count) {
  Trajectory t = test::randomTrajectory(rng, count, 0.6);
  // Move the polygon off the object origin, where Q_i is undefined.
  for (int i = 0; i < count; ++i) t.setPosition(i, t.position().controlPoint(i) + Vec3(0, 0, 1.0));
  return t;
}

TEST(TrajectoryEditor, NeverMovesTheCurrentPose) {
  std::mt19937_64 rng(81);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const int count = std::uniform_int_distribution<int>(kMinControlPoints, kMaxControlPoints)(rng);
    Trajectory t = pushedAway(rng, count);
    const TrajectoryEditor editor(parameters(count));
    const double uNow = unit(rng);
    TrajectorySample before;
    t.sample(uNow, before);
    for (int tick = 0; tick < 20; ++tick) {
      const EditStatus status = editor.apply(t, uNow, test::randomVector(rng, 1.0), randomCorrections(rng, 0.5), 0.02);
      ASSERT_TRUE(status == EditStatus::kApplied || status == EditStatus::kNothingToEdit);
    }
    TrajectorySample after;
    t.sample(uNow, after);
    EXPECT_LT((after.pose.p - before.pose.p).norm(), 1e-12) << uNow;
    EXPECT_LT(test::rotationBetween(after.orientation, before.orientation).norm(), 1e-12) << uNow;
    EXPECT_LT((after.orientation.coeffs() - before.orientation.coeffs()).norm(), 1e-12) << "sign flip";
  }
}

TEST(TrajectoryEditor, MovesOnlyThePointsAheadWithTheirGains) {
  std::mt19937_64 rng(82);
  const int count = 10;
  Trajectory t = pushedAway(rng, count);
  const Trajectory original = t;
  const TrajectoryParameters params = parameters(count);
  const TrajectoryEditor editor(params);
  const double uNow = 0.3;
  const int j = t.span(uNow);
  const Vec3 lambda(0.3, -0.5, 0.8);
  const double dt = 1e-3;
  ControlPointTwists none{};
  ASSERT_EQ(editor.apply(t, uNow, lambda, none, dt), EditStatus::kApplied);
  for (int i = 0; i < count; ++i) {
    const Vec3& x0 = original.position().controlPoint(i);
    const Quat& p0 = original.orientation().controlPoint(i);
    if (i <= j) {
      EXPECT_EQ(t.position().controlPoint(i), x0) << i;
      EXPECT_EQ(t.orientation().controlPoint(i).coeffs(), p0.coeffs()) << i;
      continue;
    }
    const double k = params.operatorGains[static_cast<std::size_t>(i)];
    const Vec6 twist = k * motionDirections(x0) * lambda;
    EXPECT_LT((t.position().controlPoint(i) - (x0 + twist.head<3>() * dt)).norm(), 1e-15) << i;
    EXPECT_LT((test::rotationBetween(t.orientation().controlPoint(i), p0) - twist.tail<3>() * dt).norm(), 1e-15);
  }
  // k_n = 1: the last point moves by the full Q_n λ dt.
  const Vec3& xn = original.position().controlPoint(count - 1);
  EXPECT_LT((t.position().controlPoint(count - 1) - xn - motionDirections(xn).topRows<3>() * lambda * dt).norm(),
            1e-15);
}

TEST(TrajectoryEditor, MergesTheCorrectionWithWorldFrameAngularVelocities) {
  std::mt19937_64 rng(83);
  Trajectory t = pushedAway(rng, 8);
  const Trajectory original = t;
  const TrajectoryEditor editor(parameters(8));
  ControlPointTwists a = randomCorrections(rng, 0.4);
  ASSERT_EQ(editor.apply(t, 0.0, Vec3::Zero(), a, 0.5), EditStatus::kApplied);
  for (int i = 4; i < 8; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_LT((t.position().controlPoint(i) - original.position().controlPoint(i) - 0.5 * a[k].linear).norm(), 1e-15);
    const Quat expected = so3Exp(0.5 * a[k].angular) * original.orientation().controlPoint(i);
    EXPECT_LT(test::rotationBetween(t.orientation().controlPoint(i), expected).norm(), 1e-15);
    EXPECT_NEAR(t.orientation().controlPoint(i).norm(), 1.0, 1e-15);
    EXPECT_GE(t.orientation().controlPoint(i - 1).dot(t.orientation().controlPoint(i)), 0.0);
  }
}

TEST(TrajectoryEditor, RejectsBadInputsWithoutChangingAnything) {
  std::mt19937_64 rng(84);
  Trajectory t = pushedAway(rng, 8);
  const TrajectoryEditor editor(parameters(8));
  ControlPointTwists a{};
  a[7].angular.x() = std::nan("");
  const Vec3 x7 = t.position().controlPoint(7);
  EXPECT_EQ(editor.apply(t, 0.0, Vec3(1, 0, 0), a, 1e-3), EditStatus::kNonFiniteInput);
  a[7].angular.setZero();
  EXPECT_EQ(editor.apply(t, 0.0, Vec3(std::nan(""), 0, 0), a, 1e-3), EditStatus::kNonFiniteInput);
  EXPECT_EQ(editor.apply(t, 0.0, Vec3(1, 0, 0), a, 0.0), EditStatus::kInvalidStep);
  EXPECT_EQ(editor.apply(t, 0.0, Vec3(1, 0, 0), a, std::nan("")), EditStatus::kNonFiniteInput);
  EXPECT_EQ(t.position().controlPoint(7), x7);
  EXPECT_EQ(editor.apply(t, 1.0, Vec3(1, 0, 0), a, 1e-3), EditStatus::kNothingToEdit);
  EXPECT_EQ(t.position().controlPoint(7), x7);
}

TEST(TrajectoryEditor, EditsNeverAllocate) {
  std::mt19937_64 rng(85);
  Trajectory t = pushedAway(rng, kMaxControlPoints);
  const TrajectoryEditor editor(parameters(kMaxControlPoints));
  const ControlPointTwists a = randomCorrections(rng, 0.1);
  test::NoAllocGuard guard;
  for (int tick = 0; tick < 100; ++tick) editor.apply(t, 0.1, Vec3(0.1, 0.2, 0.3), a, 1e-3);
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace isc
