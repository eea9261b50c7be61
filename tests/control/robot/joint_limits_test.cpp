#include "control/robot/joint_limits.hpp"

#include <gtest/gtest.h>

#include <numbers>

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

}  // namespace
}  // namespace isc
