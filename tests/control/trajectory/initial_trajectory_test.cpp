#include "control/trajectory/initial_trajectory.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/random_trajectory.hpp"

namespace isc {
namespace {

TEST(InitialTrajectory, PreGraspPoseLooksAtTheObjectFromTheApproachAxis) {
  const Pose T = preGraspPose(Vec3::UnitZ(), 0.2);
  EXPECT_LT((T.p - Vec3(0, 0, 0.2)).norm(), 1e-15);
  EXPECT_LT((T.R.col(2) + Vec3::UnitZ()).norm(), 1e-15);  // z_G = -z_O
  EXPECT_LT((T.R.col(0) - Vec3::UnitX()).norm(), 1e-15);  // x_G = x_O
  EXPECT_NEAR(T.R.determinant(), 1.0, 1e-15);

  std::mt19937_64 rng(61);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec3 axis = trial == 0 ? Vec3::UnitX() : test::randomVector(rng, 1.0).normalized();
    const Pose G = preGraspPose(axis, 0.3);
    EXPECT_LT((G.p - 0.3 * axis).norm(), 1e-15);
    EXPECT_LT((G.R.col(2) + axis).norm(), 1e-15);
    // The gripper's z axis points from its position to the object origin.
    EXPECT_LT((G.R.col(2) - (-G.p).normalized()).norm(), 1e-15);
    EXPECT_LT((G.R.transpose() * G.R - Mat3::Identity()).norm(), 1e-14);
    EXPECT_NEAR(G.R.determinant(), 1.0, 1e-14);
    if (trial > 0) {
      EXPECT_GT(G.R.col(0).dot(Vec3::UnitX()), 0.0);
    }
  }
}

TEST(InitialTrajectory, RunsStraightFromTheStartToThePreGraspPose) {
  std::mt19937_64 rng(62);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    TrajectoryParameters params;
    params.controlPointCount = std::uniform_int_distribution<int>(kMinControlPoints, kMaxControlPoints)(rng);
    params.operatorGains = TrajectoryParameters::linearGains(params.controlPointCount);
    params.approachAxis = test::randomVector(rng, 1.0).normalized();
    ASSERT_EQ(params.validate(), "");
    Pose start;
    start.p = test::randomVector(rng, 0.6);
    start.R = test::randomRotation(rng).toRotationMatrix();
    const Trajectory t = initialTrajectory(start, params);
    const Pose goal = preGraspPose(params.approachAxis, params.approachDistance);
    ASSERT_EQ(t.controlPointCount(), params.controlPointCount);
    EXPECT_LT((t.pose(0.0).p - start.p).norm(), 1e-14);
    EXPECT_TRUE(t.pose(0.0).R.isApprox(start.R, 1e-14));
    EXPECT_LT((t.pose(1.0).p - goal.p).norm(), 1e-14);
    EXPECT_TRUE(t.pose(1.0).R.isApprox(goal.R, 1e-13));
    for (int k = 0; k < 20; ++k) {
      const double u = unit(rng);
      // Greville placement: linear precision, γ0(u) = start + u (goal - start).
      EXPECT_LT((t.pose(u).p - (start.p + u * (goal.p - start.p))).norm(), 1e-14) << u;
    }
    for (int m = 1; m < params.controlPointCount; ++m) {
      EXPECT_GE(t.orientation().controlPoint(m - 1).dot(t.orientation().controlPoint(m)), 0.0);
    }
  }
}

TEST(InitialTrajectory, ParametersValidateEveryField) {
  TrajectoryParameters ok;
  EXPECT_EQ(ok.validate(), "");
  auto broken = [&](auto change) {
    TrajectoryParameters p = ok;
    change(p);
    return p.validate();
  };
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.controlPointCount = 3; }), "");
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.controlPointCount = kMaxControlPoints + 1; }), "");
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.controlPointCount = 12; }), "");  // k_n no longer 1
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.operatorGains[0] = 0.1; }), "");
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.operatorGains[4] = 1.5; }), "");
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.approachDistance = 0.0; }), "");
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.approachAxis = Vec3(1, 1, 0); }), "");
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.maxSpeed = -1.0; }), "");
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.maxAcceleration = std::nan(""); }), "");
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.maxAngularSpeed = 0.0; }), "");
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.correctionHoldThreshold = -1.0; }), "");
  EXPECT_NE(broken([](TrajectoryParameters& p) { p.controlPointCount = 3; }).find("controlPointCount"),
            std::string::npos);
}

}  // namespace
}  // namespace isc
