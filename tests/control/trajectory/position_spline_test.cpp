#include "control/trajectory/position_spline.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/random_trajectory.hpp"

namespace isc {
namespace {

PositionSpline randomSpline(std::mt19937_64& rng, int count) {
  const test::ControlPolygon c = test::randomPolygon(rng, count);
  PositionSpline s(count);
  EXPECT_TRUE(s.setControlPoints(c.positions()));
  return s;
}

TEST(PositionSpline, InterpolatesTheEndControlPoints) {
  std::mt19937_64 rng(31);
  for (int count = kMinControlPoints; count <= kMaxControlPoints; ++count) {
    const PositionSpline s = randomSpline(rng, count);
    EXPECT_LT((s.position(0.0) - s.controlPoint(0)).norm(), 1e-15);
    EXPECT_LT((s.position(1.0) - s.controlPoint(count - 1)).norm(), 1e-15);
  }
}

TEST(PositionSpline, RejectsCountsOutsideTheCapacity) {
  PositionSpline s(5);
  std::array<Vec3, kMaxControlPoints + 1> x{};
  EXPECT_FALSE(s.setControlPoints(std::span<const Vec3>(x.data(), 3)));
  EXPECT_FALSE(s.setControlPoints(std::span<const Vec3>(x.data(), x.size())));
  EXPECT_EQ(s.controlPointCount(), 5);
}

TEST(PositionSpline, DerivativesMatchCentralDifferences) {
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 1e-5;
  for (int trial = 0; trial < 300; ++trial) {
    const int count = std::uniform_int_distribution<int>(kMinControlPoints, kMaxControlPoints)(rng);
    const PositionSpline s = randomSpline(rng, count);
    const double u = unit(rng);
    const int j = s.knots().findSpan(u);
    if (u - h <= s.knots().knot(j) || u + h >= s.knots().knot(j + 1)) continue;
    const Vec3 d1 = (s.position(u + h) - s.position(u - h)) / (2 * h);
    const Vec3 d2 = (s.position(u + h) - 2 * s.position(u) + s.position(u - h)) / (h * h);
    const double scale = static_cast<double>(count * count);
    EXPECT_LT((s.derivative(u) - d1).norm(), 1e-7 * scale);
    EXPECT_LT((s.secondDerivative(u) - d2).norm(), 1e-2 * scale);
  }
}

TEST(PositionSpline, ControlPointWeightsAreTheExactPartialDerivatives) {
  std::mt19937_64 rng(33);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 1e-3;  // γ is linear in x: the difference is exact up to rounding
  for (int trial = 0; trial < 50; ++trial) {
    PositionSpline s = randomSpline(rng, 10);
    const double u = unit(rng);
    for (int i = 0; i < 10; ++i) {
      const Vec3 x = s.controlPoint(i);
      for (int k = 0; k < 3; ++k) {
        s.setControlPoint(i, x + h * Vec3::Unit(k));
        const Vec3 plus = s.position(u);
        s.setControlPoint(i, x - h * Vec3::Unit(k));
        const Vec3 minus = s.position(u);
        s.setControlPoint(i, x);
        const Vec3 expected = s.controlPointWeight(i, u) * Vec3::Unit(k);
        EXPECT_LT(((plus - minus) / (2 * h) - expected).norm(), 1e-12) << i << " " << u;
      }
    }
  }
}

TEST(PositionSpline, IsTwiceContinuouslyDifferentiableAcrossKnots) {
  std::mt19937_64 rng(34);
  for (int count = 5; count <= kMaxControlPoints; ++count) {
    const PositionSpline s = randomSpline(rng, count);
    for (int j = 4; j < count - 1; ++j) {  // interior knots u_4 .. u_{n}
      const double knot = s.knots().knot(j);
      const double left = std::nextafter(knot, 0.0);
      ASSERT_EQ(s.knots().findSpan(left), j - 1);
      ASSERT_EQ(s.knots().findSpan(knot), j);
      EXPECT_LT((s.position(left) - s.position(knot)).norm(), 1e-14);
      EXPECT_LT((s.derivative(left) - s.derivative(knot)).norm(), 1e-12);
      EXPECT_LT((s.secondDerivative(left) - s.secondDerivative(knot)).norm(), 1e-10 * count * count);
    }
  }
}

}  // namespace
}  // namespace isc
