#include "control/robot/joint_limits.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace isc {
namespace {

JointLimits limits() {
  JointLimits l;
  l.lower.setConstant(-1.0);
  l.upper.setConstant(2.0);
  l.lower[5] = -2 * std::numbers::pi;
  l.upper[5] = 2 * std::numbers::pi;
  l.margin.setConstant(0.1);
  return l;
}

TEST(JointLimits, HardAndSoftRanges) {
  const JointLimits l = limits();
  JointVector q = JointVector::Constant(1.95);
  EXPECT_TRUE(l.contains(q));
  EXPECT_FALSE(l.containsSoft(q));
  EXPECT_NEAR(l.minMargin(q), 0.05, 1e-15);
  EXPECT_TRUE(l.containsSoft(l.clampSoft(q)));
  q[2] = 2.5;
  EXPECT_FALSE(l.contains(q));
  EXPECT_NEAR(l.minMargin(q), -0.5, 1e-15);
}

TEST(JointLimits, WrapNearestPicksTheInRangeShiftClosestToTheReference) {
  const JointLimits l = limits();
  double a = 1.0;
  EXPECT_TRUE(l.wrapNearest(5, -5.0, a));
  EXPECT_NEAR(a, 1.0 - 2 * std::numbers::pi, 1e-15);
  a = 1.0;
  EXPECT_TRUE(l.wrapNearest(5, 0.5, a));
  EXPECT_EQ(a, 1.0);
  a = 3.0;  // 3, 3 - 2pi, 3 + 2pi: none within [-1, 2]
  EXPECT_FALSE(l.wrapNearest(0, 0.0, a));
  EXPECT_EQ(a, 3.0);
}

// Every joint at once (the IK's path) must choose what the per-joint rule chooses: the value
// congruent mod 2pi within the limits nearest the reference, or report that none is.
TEST(JointLimits, WrapNearestOfAllJointsAgreesWithTheJointByJointRule) {
  constexpr double kPi = std::numbers::pi;
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> wide(-3.0 * kPi + 1e-9, 3.0 * kPi - 1e-9);
  int none = 0;
  int shifted = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    JointLimits l;
    JointVector angle;
    JointVector reference;
    for (int i = 0; i < 6; ++i) {
      const double a = wide(rng), b = wide(rng);
      l.lower[i] = std::min(a, b);
      l.upper[i] = std::max(a, b);
      // Angles as the IK makes them: within ±2pi (atan2 minus a DH offset).
      angle[i] = std::uniform_real_distribution<double>(-2.0 * kPi, 2.0 * kPi)(rng);
      reference[i] = wide(rng);
    }
    if (trial % 10 == 0) angle[trial % 6] = kPi;  // the boundary of the representative
    bool expectedFound = true;
    JointVector expected = angle;
    for (int i = 0; i < 6; ++i) {
      double a = std::remainder(angle[i], 2.0 * kPi);
      if (l.wrapNearest(i, reference[i], a)) {
        expected[i] = a;
      } else {
        expectedFound = false;
      }
    }
    JointVector all = angle;
    const bool found = l.wrapNearest(reference, all);
    ASSERT_EQ(found, expectedFound) << "trial " << trial;
    if (!found) {
      EXPECT_EQ(all, angle);  // untouched
      ++none;
      continue;
    }
    EXPECT_LT((all - expected).cwiseAbs().maxCoeff(), 1e-12) << "trial " << trial;
    EXPECT_TRUE(l.contains(all));
    shifted += (all - angle).cwiseAbs().maxCoeff() > 1.0 ? 1 : 0;
  }
  EXPECT_GT(none, 1000);
  EXPECT_GT(shifted, 1000);
}

}  // namespace
// Along a path the reference is the previous solution, a small step from a congruent value:
// the six-joint wrap settles most joints from the nearest candidate alone, and must still pick
// exactly (bit for bit) what the rule picks, also where that candidate lies
// just beyond a limit and the next one has to be taken.
TEST(JointLimits, WrapNearestOfAllJointsAlongAPathIsTheRulesChoiceExactly) {
  constexpr double kPi = std::numbers::pi;
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int beyond = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    JointLimits l;
    JointVector angle;
    JointVector reference;
    for (int i = 0; i < 6; ++i) {
      angle[i] = kPi * u(rng);
      const double k = std::round(u(rng));  // -1, 0, 1
      reference[i] = angle[i] + 2.0 * kPi * k + 0.2 * u(rng);
      l.lower[i] = std::min(reference[i], angle[i] + 2.0 * kPi * k) - 2.0 * std::fabs(u(rng));
      l.upper[i] = std::max(reference[i], angle[i] + 2.0 * kPi * k) + 2.0 * std::fabs(u(rng));
      if (trial % 4 == 0 && i == trial % 6) {
        // The nearest candidate just beyond the upper limit.
        l.upper[i] = angle[i] + 2.0 * kPi * k - 1e-9;
        l.lower[i] = std::min(l.lower[i], l.upper[i] - 7.0);
        ++beyond;
      }
    }
    // The rule itself: of x + 2pi k, k = 0, -1, 1, -2, 2, the first nearest within the limits.
    JointVector expected = angle;
    bool expectedFound = true;
    for (int i = 0; i < 6; ++i) {
      double best = std::numeric_limits<double>::quiet_NaN();
      for (const double k : {0.0, -1.0, 1.0, -2.0, 2.0}) {
        const double c = angle[i] + k * 6.283185307179586476925;
        if (c >= l.lower[i] && c <= l.upper[i] && !(std::fabs(c - reference[i]) >= std::fabs(best - reference[i]))) best = c;
      }
      expected[i] = best;
      expectedFound = expectedFound && !std::isnan(best);
    }
    JointVector all = angle;
    ASSERT_EQ(l.wrapNearest(reference, all), expectedFound) << "trial " << trial;
    if (expectedFound) {
      EXPECT_EQ(all, expected) << "trial " << trial;
    }
  }
  EXPECT_GT(beyond, 4000);
}

}  // namespace isc
