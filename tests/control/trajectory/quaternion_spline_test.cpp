#include "control/trajectory/quaternion_spline.hpp"

#include <gtest/gtest.h>

#include <random>

#include "control/math/so3.hpp"
#include "tests/support/random_trajectory.hpp"

namespace isc {
namespace {

QuaternionSpline randomSpline(std::mt19937_64& rng, int count, double maxStep = 1.2) {
  const test::ControlPolygon c = test::randomPolygon(rng, count, maxStep);
  QuaternionSpline s(count);
  EXPECT_TRUE(s.setControlPoints(c.orientations()));
  return s;
}

double rotationDistance(const Quat& a, const Quat& b) {
  return test::rotationBetween(a, b).norm();
}

TEST(QuaternionSpline, StaysUnitAndInterpolatesTheEnds) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int count = kMinControlPoints; count <= kMaxControlPoints; ++count) {
    const QuaternionSpline s = randomSpline(rng, count);
    EXPECT_LT(rotationDistance(s.orientation(0.0), s.controlPoint(0)), 1e-14);
    EXPECT_LT(rotationDistance(s.orientation(1.0), s.controlPoint(count - 1)), 1e-13);
    for (int trial = 0; trial < 100; ++trial) EXPECT_NEAR(s.orientation(unit(rng)).norm(), 1.0, 1e-15);
  }
}

TEST(QuaternionSpline, EqualControlPointsGiveAConstantCurve) {
  std::mt19937_64 rng(42);
  const Quat q = test::randomRotation(rng);
  std::array<Quat, 9> p;
  p.fill(q);
  p[4].coeffs() = -q.coeffs();  // same rotation, other sign
  QuaternionSpline s(9);
  ASSERT_TRUE(s.setControlPoints(p));
  for (int k = 0; k <= 100; ++k) {
    const double u = k / 100.0;
    EXPECT_LT(rotationDistance(s.orientation(u), q), 1e-15) << u;
    EXPECT_LT(s.angularVelocity(u).norm(), 1e-13) << u;
  }
}

TEST(QuaternionSpline, KeepsConsecutiveControlPointsInOneHemisphere) {
  std::mt19937_64 rng(43);
  QuaternionSpline s = randomSpline(rng, 12);
  for (int trial = 0; trial < 200; ++trial) {
    const int i = std::uniform_int_distribution<int>(0, 11)(rng);
    Quat q = s.controlPoint(i) * so3Exp(test::randomVector(rng, 0.3));
    if (trial % 2 == 0) q.coeffs() = -q.coeffs();
    ASSERT_TRUE(s.setControlPoint(i, q));
    EXPECT_LT(rotationDistance(s.controlPoint(i), q), 1e-15);
    for (int m = 1; m < 12; ++m) EXPECT_GE(s.controlPoint(m - 1).dot(s.controlPoint(m)), 0.0) << m;
  }
  Quat bad(std::nan(""), 0, 0, 0);
  EXPECT_FALSE(s.setControlPoint(3, bad));
  EXPECT_TRUE(s.controlPoint(3).coeffs().allFinite());
}

TEST(QuaternionSpline, AngularVelocityMatchesCentralDifferences) {
  std::mt19937_64 rng(44);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 1e-6;
  for (int trial = 0; trial < 300; ++trial) {
    const int count = std::uniform_int_distribution<int>(kMinControlPoints, kMaxControlPoints)(rng);
    const QuaternionSpline s = randomSpline(rng, count);
    const double u = unit(rng);
    const int j = s.knots().findSpan(u);
    if (u - h <= s.knots().knot(j) || u + h >= s.knots().knot(j + 1)) continue;
    const Vec3 fd = test::rotationBetween(s.orientation(u + h), s.orientation(u - h)) / (2 * h);
    EXPECT_LT((s.angularVelocity(u) - fd).norm(), 1e-6 * count * count) << u;
  }
}

TEST(QuaternionSpline, IsContinuouslyDifferentiableAcrossKnots) {
  std::mt19937_64 rng(45);
  for (int count = 5; count <= kMaxControlPoints; ++count) {
    const QuaternionSpline s = randomSpline(rng, count);
    for (int j = 4; j < count - 1; ++j) {
      const double knot = s.knots().knot(j);
      const double left = std::nextafter(knot, 0.0);
      ASSERT_EQ(s.knots().findSpan(left), j - 1);
      const Quat a = s.orientation(left);
      const Quat b = s.orientation(knot);
      EXPECT_LT((a.coeffs() - b.coeffs()).norm(), 1e-13) << "orientation or its sign jumps at u_" << j;
      EXPECT_LT((s.angularVelocity(left) - s.angularVelocity(knot)).norm(), 1e-11) << j;
    }
  }
}

// ∂η/∂δθ_i by central differences: p_i ← exp(±h e_k) p_i, column k = log(η(+) η(-)⁻¹) / 2h.
TEST(QuaternionSpline, ControlPointJacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(46);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 1e-6;
  for (int trial = 0; trial < 100; ++trial) {
    const int count = std::uniform_int_distribution<int>(kMinControlPoints, kMaxControlPoints)(rng);
    QuaternionSpline s = randomSpline(rng, count, trial % 4 == 0 ? 0.05 : 1.5);
    // The ends, interior knots (where the span changes) and random points.
    double u = trial == 0 ? 0.0 : (trial == 1 ? 1.0 : unit(rng));
    if (trial % 5 == 2) u = s.knots().knot(3 + trial % (count - 2));
    Quat q;
    Mat3 R;
    OrientationSensitivity sensitivity;
    s.evaluate(cumulativeBasis(basisValues(s.knots(), u)), q, R, sensitivity);
    std::array<Mat3, kActivePoints> jacobian;
    for (int k = 0; k < kActivePoints; ++k) jacobian[static_cast<std::size_t>(k)] = sensitivity.block(k);
    // The corrector's product (∂η/∂δθ)ᵀ g, formed without the blocks, is the blocks' transpose.
    const Vec3 g(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
    std::array<Vec3, kActivePoints> projected;
    sensitivity.transposeTimes(g, projected);
    for (int k = 0; k < kActivePoints; ++k) {
      const Vec3 expected = jacobian[static_cast<std::size_t>(k)].transpose() * g;
      EXPECT_LT((projected[static_cast<std::size_t>(k)] - expected).norm(), 1e-14 * (1.0 + g.norm())) << "k=" << k;
    }
    EXPECT_LT(rotationDistance(q, s.orientation(u)), 1e-15);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);  // unit without a division (one Newton step)
    EXPECT_TRUE(R.isApprox(q.toRotationMatrix(), 1e-15));
    const int first = s.knots().findSpan(u) - 3;
    Mat3 sum = Mat3::Zero();
    for (int i = 0; i < count; ++i) {
      const Quat p = s.controlPoint(i);
      Mat3 fd;
      for (int k = 0; k < 3; ++k) {
        s.setControlPoint(i, so3Exp(h * Vec3::Unit(k)) * p);
        const Quat plus = s.orientation(u);
        s.setControlPoint(i, so3Exp(-h * Vec3::Unit(k)) * p);
        const Quat minus = s.orientation(u);
        fd.col(k) = test::rotationBetween(plus, minus) / (2 * h);
      }
      s.setControlPoint(i, p);
      const int k = i - first;
      const Mat3 analytic = (k >= 0 && k < kActivePoints) ? jacobian[static_cast<std::size_t>(k)] : Mat3::Zero();
      EXPECT_LT((analytic - fd).norm(), 1e-8) << "i=" << i << " u=" << u << "\n" << analytic << "\n" << fd;
      sum += analytic;
    }
    EXPECT_LT((sum - Mat3::Identity()).norm(), 1e-12);  // a common rotation moves η with it
  }
}

}  // namespace
}  // namespace isc
