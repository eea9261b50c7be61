#include "control/costs/cost_sum.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "control/robot/manipulability.hpp"
#include "tests/support/test_scene.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

class ConstraintCostTest : public ::testing::Test {
 protected:
  ViperModel model = test::viper850();
  ConstraintCost cost{model.limits(), test::workCell(), test::workCellParameters()};
  LinkFrames camera = [this] {
    LinkFrames f;
    linkFrames(model, (JointVector() << 0.2, -1.2, 2.2, 0.0, 0.6, 0.0).finished(), f);
    return f;
  }();
};

TEST_F(ConstraintCostTest, ObstaclesPlacedOnceGiveThePerSampleResultBitForBit) {
  // GIVEN a run of samples with the camera arm held fixed (as in one corrector step),
  // each with its own warm starts carried along
  std::mt19937_64 rng(402);
  std::normal_distribution<double> step(0.0, 0.02);
  PlacedObstacles obstacles;
  cost.collisionCost().placeObstacles(camera, obstacles);
  CollisionWarmStart warm_a, warm_b;
  JointVector q = (JointVector() << 0.1, -0.5, 2.4, 0.3, 0.9, 0.2).finished();
  for (int n = 0; n < 500; ++n) {
    for (int i = 0; i < 6; ++i) q[i] += step(rng);
    LinkFrames f;
    linkFrames(model, q, f);
    const WristCentreJacobian J = wristCentreJacobian(f);
    const CostBreakdown a = cost.evaluate(f, J, q, camera, &warm_a);
    const CostBreakdown b = cost.evaluate(f, J, q, obstacles, &warm_b);
    // THEN every term and the gradient are identical
    EXPECT_EQ(a.H, b.H) << n;
    EXPECT_EQ(a.H_C, b.H_C) << n;
    EXPECT_EQ(a.gradient, b.gradient) << n;
  }
}

TEST_F(ConstraintCostTest, SumOfTheTermsOfEq18PlusCollision) {
  std::mt19937_64 rng(401);
  const JointLimits& l = model.limits();
  int all_three = 0;
  for (int n = 0; n < 2000; ++n) {
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = std::uniform_real_distribution<double>(l.lower[i], l.upper[i])(rng);
    const CostBreakdown b = cost.evaluate(model, q, camera);
    LinkFrames f;
    linkFrames(model, q, f);
    const CostValue jl = cost.jointLimitCost().evaluate(q);
    const CostValue s = cost.singularityCost().evaluate(f);
    const CostValue c = cost.collisionCost().evaluate(f, camera);
    EXPECT_DOUBLE_EQ(b.H_JL, jl.H);
    EXPECT_DOUBLE_EQ(b.H_S, s.H);
    EXPECT_DOUBLE_EQ(b.H_C, c.H);
    EXPECT_DOUBLE_EQ(b.H, jl.H + s.H + c.H);
    EXPECT_LE((b.gradient - (jl.gradient + s.gradient + c.gradient)).norm(), 1e-12 * (1.0 + b.gradient.norm()));
    all_three += b.H_JL > 0.0 && b.H_S > 0.0 && b.H_C > 0.0;
  }
  EXPECT_GT(all_three, 10);
}

TEST_F(ConstraintCostTest, ParametersAreValidatedByName) {
  CostParameters p = test::workCellParameters();
  EXPECT_EQ(p.validate(), "");
  p.collision.d_safe = 0.0;
  EXPECT_NE(p.validate().find("collision.safe_distance_m"), std::string::npos);
  EXPECT_THROW(ConstraintCost(model.limits(), test::workCell(), p), std::invalid_argument);
  p = test::workCellParameters();
  p.singularity.k_S = std::nan("");
  EXPECT_NE(p.validate().find("singularity.weight"), std::string::npos);
  p = test::workCellParameters();
  p.joint_limits.q_th[0] = -0.1;
  EXPECT_NE(p.validate().find("joint_limits.band_deg"), std::string::npos);
}

TEST_F(ConstraintCostTest, EvaluateDoesNotAllocate) {
  // The gripper sunk in the table (libccd MPR, see collision_cost_test), then the same arm
  // near the wrist singularity and in a joint-limit band.
  const JointVector in_table = (JointVector() << 0.16, -0.08, 2.60, 0.35, 1.14, 0.22).finished();
  JointVector in_bands = in_table;
  in_bands[4] = 0.01;
  in_bands[0] = model.limits().upper[0] - 0.1;
  std::size_t allocations = 0;
  CostBreakdown a, b;
  {
    test::NoAllocGuard guard;
    a = cost.evaluate(model, in_table, camera);
    b = cost.evaluate(model, in_bands, camera);
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0u);
  EXPECT_GT(a.H_C, 0.0);
  EXPECT_GT(b.H_JL, 0.0);
  EXPECT_GT(b.H_S, 0.0);
}

}  // namespace
}  // namespace isc
