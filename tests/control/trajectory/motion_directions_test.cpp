#include "control/trajectory/motion_directions.hpp"

#include <gtest/gtest.h>

#include <random>

#include "control/math/so3.hpp"
#include "control/trajectory/initial_trajectory.hpp"
#include "tests/support/random_trajectory.hpp"

namespace isc {
namespace {

/// A control point at x whose gripper z axis points at the object origin.
Quat pointingAt(const Vec3& x, std::mt19937_64& rng) {
  const Pose look = preGraspPose(x.normalized(), x.norm());
  const Quat spin = so3Exp(std::uniform_real_distribution<double>(-3.0, 3.0)(rng) * Vec3::UnitZ());
  return Quat(look.R) * spin;  // any roll about the line of sight still points at it
}

struct StepError {
  double distance;
  double pointing;
};

StepError stepErrors(const Vec3& x, const Quat& p, int direction, double h) {
  const MotionDirectionMatrix Q = motionDirections(x);
  const Vec3 x1 = x + h * Q.col(direction).head<3>();
  const Quat p1 = so3Exp(h * Q.col(direction).tail<3>()) * p;
  const Vec3 z1 = p1.toRotationMatrix().col(2);
  return {std::abs(x1.norm() - x.norm()), (z1 - (-x1).normalized()).norm()};
}

TEST(MotionDirections, SphereMotionsKeepDistanceAndPointingToSecondOrder) {
  std::mt19937_64 rng(71);
  std::uniform_real_distribution<double> radius(0.2, 0.8);
  for (int trial = 0; trial < 100; ++trial) {
    // Keep x off both rotation axes (else the step is 0) and off their normal planes (there the
    // second-order pointing error cancels and the third order shows: ratio 8, not 4).
    auto inBand = [](double c) { return std::abs(c) > 0.2 && std::abs(c) < 0.9; };
    Vec3 x;
    do {
      x = radius(rng) * test::randomVector(rng, 1.0).normalized();
    } while (!inBand(x.normalized().x()) || !inBand(x.normalized().y()));
    const Quat p = pointingAt(x, rng);
    for (int direction = 0; direction < 2; ++direction) {
      const double h = 1e-3;
      const StepError big = stepErrors(x, p, direction, h);
      const StepError small = stepErrors(x, p, direction, h / 2);
      EXPECT_LT(big.distance, h * h / x.norm()) << direction;
      EXPECT_NEAR(big.distance / small.distance, 4.0, 0.05) << direction << " " << x.transpose();
      EXPECT_NEAR(big.pointing / small.pointing, 4.0, 0.05) << direction << " " << x.transpose();
    }
  }
}

TEST(MotionDirections, SphereMotionsAreOneRigidRotationAboutTheObjectAxes) {
  std::mt19937_64 rng(72);
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 x = test::randomVector(rng, 0.5) + Vec3(0.0, 0.0, 0.4);
    const MotionDirectionMatrix Q = motionDirections(x);
    const Vec3 axes[2] = {Vec3::UnitY(), Vec3::UnitX()};
    for (int direction = 0; direction < 2; ++direction) {
      const Vec3 omega = Q.col(direction).tail<3>();
      EXPECT_LT((omega - axes[direction] / x.norm()).norm(), 1e-15);
      // The linear part is the velocity of x under that same rotation about the origin.
      const Vec3 fd = (so3Exp(h * omega) * x - so3Exp(-h * omega) * x) / (2 * h);
      EXPECT_LT((Q.col(direction).head<3>() - fd).norm(), 1e-9);
      EXPECT_LE(Q.col(direction).head<3>().norm(), 1.0 + 1e-15);
    }
  }
}

TEST(MotionDirections, LineOfSightRotationTurnsInPlace) {
  std::mt19937_64 rng(73);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 x = test::randomVector(rng, 0.5) + Vec3(0.0, 0.0, 0.4);
    const Quat p = pointingAt(x, rng);
    const MotionDirectionMatrix Q = motionDirections(x);
    EXPECT_EQ(Q.col(2).head<3>(), Vec3::Zero());
    const Vec3 s = -x.normalized();
    // At 1/‖P_s,i‖ rad/s per unit λ, as m_1 and m_2 (issue #17 §2: commensurate directions).
    EXPECT_LT((Q.col(2).tail<3>() - s / x.norm()).norm(), 1e-14);
    const double angle = 0.3;
    const Quat p1 = so3Exp(angle * x.norm() * Q.col(2).tail<3>()) * p;
    const Mat3 R0 = p.toRotationMatrix();
    const Mat3 R1 = p1.toRotationMatrix();
    EXPECT_LT((R1.col(2) - R0.col(2)).norm(), 1e-14);  // still looking at the object
    EXPECT_NEAR(std::acos(std::clamp(R1.col(0).dot(R0.col(0)), -1.0, 1.0)), angle, 1e-12);
    EXPECT_GT(R0.col(0).cross(R1.col(0)).dot(s), 0.0);  // turned positively about s_i
  }
}

TEST(MotionDirections, AtTheObjectOriginTheDirectionsVanish) {
  EXPECT_EQ(motionDirections(Vec3::Zero()), MotionDirectionMatrix::Zero());
  EXPECT_EQ(motionDirections(Vec3(std::nan(""), 0, 0)), MotionDirectionMatrix::Zero());
}

TEST(MotionDirections, OperatorTwistScalesQByTheGain) {
  const Vec3 x(0.1, -0.2, 0.3);
  const Vec3 lambda(0.4, -0.7, 0.2);
  const ControlPointTwist t = operatorTwist(x, 0.5, lambda);
  const Vec6 expected = 0.5 * motionDirections(x) * lambda;
  EXPECT_LT((t.linear - expected.head<3>()).norm(), 1e-16);
  EXPECT_LT((t.angular - expected.tail<3>()).norm(), 1e-16);
  EXPECT_EQ(operatorTwist(x, 0.0, lambda).linear, Vec3::Zero());
}

}  // namespace
}  // namespace isc
