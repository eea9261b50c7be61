#include "control/costs/joint_limit_cost.hpp"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "tests/support/alloc_counter.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

class JointLimitCostTest : public ::testing::Test {
 protected:
  ViperModel model = test::viper850();
  JointLimitCostParameters params() const {
    JointLimitCostParameters p;
    p.k_JL = 2.5;
    p.q_th << 0.3, 0.2, 0.25, 0.3, 0.3, 0.4;  // per-joint bands
    return p;
  }
};

TEST_F(JointLimitCostTest, ZeroBetweenTheBandsQuadraticInside) {
  const JointLimitCost cost(model.limits(), params());
  const JointLimits& l = model.limits();
  JointVector q = 0.5 * (l.lower + l.upper);
  EXPECT_EQ(cost.evaluate(q).H, 0.0);
  EXPECT_TRUE(cost.evaluate(q).gradient.isZero(0.0));
  // GIVEN joint 2 0.1 rad inside its upper band, THEN h = 0.1² and dH/dq2 = 2 k 0.1 > 0.
  q[2] = l.upper[2] - 0.25 + 0.1;
  const CostValue c = cost.evaluate(q);
  EXPECT_NEAR(c.H, 2.5 * 0.01, 1e-12);
  EXPECT_NEAR(c.gradient[2], 2 * 2.5 * 0.1, 1e-12);
  // Lower band: the gradient pushes q up (descent increases q).
  q = 0.5 * (l.lower + l.upper);
  q[1] = l.lower[1] + 0.2 - 0.05;
  EXPECT_NEAR(cost.evaluate(q).H, 2.5 * 0.0025, 1e-12);
  EXPECT_LT(cost.evaluate(q).gradient[1], 0.0);
}

TEST_F(JointLimitCostTest, GradientMatchesCentralDifferencesInAndAcrossTheBands) {
  const JointLimitCost cost(model.limits(), params());
  const JointLimits& l = model.limits();
  std::mt19937_64 rng(101);
  constexpr double h = 1e-6;
  double worst = 0.0;
  int active = 0;
  for (int n = 0; n < 3000; ++n) {
    JointVector q;
    for (int i = 0; i < 6; ++i) {
      // Half the samples within 0.5 rad of a limit, so bands and their edges are well covered.
      std::uniform_real_distribution<double> near(-0.5, 0.5);
      const double r = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
      q[i] = r < 0.25 ? l.upper[i] + near(rng) : r < 0.5 ? l.lower[i] + near(rng)
                                                          : std::uniform_real_distribution<double>(l.lower[i], l.upper[i])(rng);
    }
    const CostValue c = cost.evaluate(q);
    if (c.H > 0.0) ++active;
    for (int k = 0; k < 6; ++k) {
      JointVector qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const double fd = (cost.evaluate(qp).H - cost.evaluate(qm).H) / (2 * h);
      worst = std::max(worst, std::fabs(fd - c.gradient[k]));
    }
  }
  EXPECT_GT(active, 1000);
  EXPECT_LE(worst, 1e-6);  // FD of a C¹ piecewise quadratic: error ≤ k h at an edge, rounding elsewhere
}

TEST_F(JointLimitCostTest, ContinuouslyDifferentiableAtTheBandEdge) {
  const JointLimitCost cost(model.limits(), params());
  const JointLimits& l = model.limits();
  JointVector q = 0.5 * (l.lower + l.upper);
  const double edge = l.upper[0] - 0.3;
  q[0] = edge - 1e-9;
  const CostValue below = cost.evaluate(q);
  q[0] = edge + 1e-9;
  const CostValue above = cost.evaluate(q);
  EXPECT_NEAR(below.H, above.H, 1e-15);
  EXPECT_NEAR(below.gradient[0], above.gradient[0], 1e-8);
}

TEST_F(JointLimitCostTest, RejectsBadParametersByName) {
  JointLimitCostParameters p = params();
  p.q_th[3] = 0.0;
  try {
    JointLimitCost c(model.limits(), p);
    FAIL() << "accepted q_th = 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("band_deg"), std::string::npos);
  }
  p = params();
  p.q_th[2] = 10.0;  // wider than half the range
  EXPECT_THROW(JointLimitCost(model.limits(), p), std::invalid_argument);
  p = params();
  p.k_JL = -1.0;
  EXPECT_THROW(JointLimitCost(model.limits(), p), std::invalid_argument);
}

TEST_F(JointLimitCostTest, EvaluateDoesNotAllocate) {
  const JointLimitCost cost(model.limits(), params());
  JointVector q = model.limits().upper;
  test::NoAllocGuard guard;
  const CostValue c = cost.evaluate(q);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(c.H, 0.0);
}

}  // namespace
}  // namespace isc
