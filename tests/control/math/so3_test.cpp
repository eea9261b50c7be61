#include "control/math/so3.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include "tests/support/random_trajectory.hpp"

namespace isc {
namespace {

constexpr double kPi = std::numbers::pi;

Vec3 randomRotationVector(std::mt19937_64& rng, double maxAngle) {
  const Vec3 axis = test::randomRotation(rng).vec().normalized();
  return std::uniform_real_distribution<double>(0.0, maxAngle)(rng) * axis;
}

TEST(So3, ExpIsTheFullAngleRotation) {
  const Vec3 v(0.3, -0.2, 0.5);
  const Eigen::AngleAxisd reference(v.norm(), v.normalized());
  EXPECT_TRUE(so3Exp(v).toRotationMatrix().isApprox(reference.toRotationMatrix(), 1e-15));
  EXPECT_NEAR(so3Exp(v).norm(), 1.0, 1e-15);
  EXPECT_EQ(so3Exp(Vec3::Zero()).coeffs(), Quat::Identity().coeffs());
}

TEST(So3, LogOfExpIsTheIdentityUpToPi) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec3 v = randomRotationVector(rng, kPi - 1e-6);
    EXPECT_LT((so3Log(so3Exp(v)) - v).norm(), 1e-13) << v.transpose();
  }
}

TEST(So3, LogTakesTheNonNegativeRepresentativeAndStaysWithinPi) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 2000; ++trial) {
    const Quat q = test::randomRotation(rng);
    Quat minus = q;
    minus.coeffs() = -q.coeffs();
    const Vec3 v = so3Log(q);
    EXPECT_LE(v.norm(), kPi + 1e-15);
    EXPECT_LT((so3Log(minus) - v).norm(), 1e-15);
    EXPECT_TRUE(so3Exp(v).toRotationMatrix().isApprox(q.toRotationMatrix(), 1e-13));
  }
}

TEST(So3, ExpOfLogRoundTripsNearTheIdentity) {
  std::mt19937_64 rng(13);
  for (const double angle : {0.0, 1e-300, 1e-12, 1e-8, 1e-6, 1e-5, 1e-4, 1e-3, 0.099, 0.101}) {
    const Vec3 v = angle * test::randomRotation(rng).vec().normalized();
    const Quat q = so3Exp(v);
    EXPECT_LT((so3Log(q) - v).norm(), 1e-16 + 1e-15 * angle) << angle;
    EXPECT_LT((so3Exp(so3Log(q)).coeffs() - q.coeffs()).norm(), 1e-16) << angle;
  }
}

TEST(So3, ExpOfLogRoundTripsNearPi) {
  std::mt19937_64 rng(14);
  for (const double gap : {0.0, 1e-12, 1e-9, 1e-6, 1e-3}) {
    const Vec3 axis = test::randomRotation(rng).vec().normalized();
    const Quat q = so3Exp((kPi - gap) * axis);
    const Vec3 v = so3Log(q);
    EXPECT_NEAR(v.norm(), kPi - gap, 1e-14) << gap;
    EXPECT_LT((so3Exp(v).coeffs() - q.coeffs()).norm(), 1e-14) << gap;
    if (gap > 0.0) {
      EXPECT_LT((v - (kPi - gap) * axis).norm(), 1e-14) << gap;
    }
  }
}

TEST(So3, JacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(15);
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    // Include the small-angle series branch and angles close to pi.
    const double maxAngle = trial % 3 == 0 ? 0.09 : 3.0;
    const Vec3 v = randomRotationVector(rng, maxAngle);
    const Quat q = so3Exp(v);
    Mat3 left, right;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = h * Vec3::Unit(k);
      left.col(k) = (so3Log(so3Exp(v + e) * q.conjugate()) - so3Log(so3Exp(v - e) * q.conjugate())) / (2 * h);
      right.col(k) = (so3Log(q.conjugate() * so3Exp(v + e)) - so3Log(q.conjugate() * so3Exp(v - e))) / (2 * h);
    }
    EXPECT_LT((so3LeftJacobian(v) - left).norm(), 1e-8) << v.transpose();
    EXPECT_LT((so3RightJacobian(v) - right).norm(), 1e-8) << v.transpose();
    EXPECT_LT((so3LeftJacobianInverse(v) * so3LeftJacobian(v) - Mat3::Identity()).norm(), 1e-12);
    EXPECT_LT((so3RightJacobianInverse(v) * so3RightJacobian(v) - Mat3::Identity()).norm(), 1e-12);
    Quat qc;
    Mat3 Jl;
    so3ExpAndLeftJacobian(v, qc, Jl);
    EXPECT_LT((qc.coeffs() - q.coeffs()).norm(), 1e-15);
    EXPECT_LT((Jl - so3LeftJacobian(v)).norm(), 1e-15);
  }
}

// The spline's polynomial path (no square root, no sin/cos) against closed forms in long
// double (independent of the polynomials, no cancellation at these angles) and against the
// general path, across the whole range where it is used (θ < kPolynomialAngle).
TEST(So3, SmallAngleExpAndJacobianCoefficientsMatchTheClosedForms) {
  std::mt19937_64 rng(12);
  for (int trial = 0; trial < 4000; ++trial) {
    // Half the trials below kSeriesAngle, where the general path has its own series.
    const double bound = trial % 2 == 0 ? so3detail::kSeriesAngle : so3detail::kPolynomialAngle;
    const Vec3 v = trial == 0 ? Vec3::Zero() : randomRotationVector(rng, bound);
    const double theta = v.norm();
    Quat q;
    double a = 0.0;
    double b = 0.0;
    so3ExpAndLeftJacobianCoefficientsSmall(v, v.squaredNorm(), q, a, b);
    const Eigen::AngleAxisd reference(theta, theta > 0.0 ? Vec3(v / theta) : Vec3::UnitX());
    EXPECT_LT((q.toRotationMatrix() - reference.toRotationMatrix()).norm(), 6e-16) << theta;
    EXPECT_NEAR(q.norm(), 1.0, 3e-16) << theta;
    EXPECT_NEAR(q.w(), std::cos(0.5 * theta), 2.5e-16) << theta;
    Quat qg;
    double ag = 0.0;
    double bg = 0.0;
    so3ExpAndLeftJacobianCoefficients(v, qg, ag, bg);
    EXPECT_LT((q.coeffs() - qg.coeffs()).norm(), 4e-16) << theta;
    EXPECT_NEAR(a, ag, 3e-16) << theta;
    if (theta > 0.02) {
      // (1 − cos θ)/θ² as 2 sin²(θ/2)/θ², and (θ − sin θ)/θ³ in long double, whose 11 extra
      // bits absorb the cancellation (~eps/θ² relative) down to θ = 0.02.
      const long double t = theta;
      const long double s = std::sin(0.5L * t);
      EXPECT_NEAR(a, static_cast<double>(2.0L * s * s / (t * t)), 3e-16) << theta;
      EXPECT_NEAR(b, static_cast<double>((t - std::sin(t)) / (t * t * t)), 1e-16) << theta;
    }
  }
}

TEST(So3, LeftJacobianInverseIsFiniteAtPi) {
  const Mat3 J = so3LeftJacobianInverse(kPi * Vec3::UnitX());
  EXPECT_TRUE(J.allFinite());
  EXPECT_LT((J * so3LeftJacobian(kPi * Vec3::UnitX()) - Mat3::Identity()).norm(), 1e-12);
}

}  // namespace
}  // namespace isc
