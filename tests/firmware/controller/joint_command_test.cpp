// The gripper arm's joint command (firmware/controller/joint_command.hpp): it arrives on a
// target without overshoot, within the velocity and acceleration limits, follows a moving
// target without lag, brakes to rest, and stays quiet on a target jittered by vision noise —
// where commanding error/T under the acceleration limit oscillated for ever.
#include "firmware/controller/joint_command.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace isc {
namespace {

constexpr double kDt = 0.001;

JointLimits wide() {
  JointLimits l;
  l.lower = JointVector::Constant(-10.0);
  l.upper = JointVector::Constant(10.0);
  return l;
}

CommandLimits limits() {
  CommandLimits c;
  c.maxVelocity = JointVector::Constant(1.0);
  c.maxAcceleration = JointVector::Constant(4.0);
  return c;
}

TEST(JointCommand, GivenATargetAtRestThenTheCommandArrivesWithoutOvershootWithinTheLimits) {
  JointCommandState s;
  const JointVector target = JointVector::Constant(0.3);
  JointVector previousVelocity = JointVector::Zero();
  double maxPassed = 0.0;
  for (int k = 0; k < 2000; ++k) {
    stepJointCommand(s, target, limits(), wide(), kDt);
    maxPassed = std::max(maxPassed, (s.q - target).maxCoeff());
    EXPECT_LE(s.qdot.cwiseAbs().maxCoeff(), 1.0 + 1e-12);
    EXPECT_LE(((s.qdot - previousVelocity) / kDt).cwiseAbs().maxCoeff(), 4.0 + 1e-6);
    previousVelocity = s.qdot;
  }
  EXPECT_LE(maxPassed, 1e-12);  // never beyond the target
  EXPECT_LT((s.q - target).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(s.qdot.cwiseAbs().maxCoeff(), 1e-6);
  // Time-optimal within a tick or two: 0.3 rad at 4 rad/s² and 1 rad/s takes 0.55 s.
  JointCommandState t;
  int ticks = 0;
  while ((t.q - target).cwiseAbs().maxCoeff() > 1e-6 && ticks < 2000) {
    stepJointCommand(t, target, limits(), wide(), kDt);
    ++ticks;
  }
  EXPECT_NEAR(ticks * kDt, 0.55, 0.02);
}

TEST(JointCommand, GivenAMovingTargetThenItIsFollowedWithoutLag) {
  JointCommandState s;
  for (int k = 0; k < 3000; ++k) {
    stepJointCommand(s, JointVector::Constant(0.4 * k * kDt), limits(), wide(), kDt);
  }
  EXPECT_LT((s.q - JointVector::Constant(0.4 * 2999 * kDt)).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(s.qdot[0], 0.4, 1e-6);
}

TEST(JointCommand, GivenATargetJitteredByVisionNoiseThenTheCommandStaysNearIt) {
  // A still target seen through 2 mrad of noise at 30 Hz, held between samples (what the IK
  // of a noisy object estimate gives, before the estimator's filter).
  JointCommandState s;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.002);
  JointVector target = JointVector::Zero();
  double worst = 0.0;
  for (int k = 0; k < 20000; ++k) {
    if (k % 33 == 0) {
      for (int i = 0; i < 6; ++i) target[i] = noise(rng);
    }
    stepJointCommand(s, target, limits(), wide(), kDt);
    if (k > 1000) worst = std::max(worst, s.q.cwiseAbs().maxCoeff());
  }
  // Bounded by the noise (σ = 2 mrad: 4.4σ over 600 samples ~ 9 mrad), not pumped up: the
  // first law (velocity error/T, then the acceleration limit) reached 50 mrad and more here.
  EXPECT_LT(worst, 0.012);
}

TEST(JointCommand, GivenNoTargetThenTheCommandBrakesToRestAtTheAccelerationLimit) {
  JointCommandState s;
  s.qdot = JointVector::Constant(1.0);
  s.haveTarget = true;
  int ticks = 0;
  while (s.qdot.maxCoeff() > 0.0 && ticks < 1000) {
    const JointVector before = s.qdot;
    brakeJointCommand(s, limits(), wide(), kDt);
    EXPECT_LE(s.qdot[0], before[0]);
    ++ticks;
  }
  EXPECT_EQ(ticks, 250);  // 1 rad/s at 4 rad/s²
  EXPECT_FALSE(s.haveTarget);
  EXPECT_NEAR(s.q[0], 0.125, 1e-3);
}

TEST(JointCommand, TheSoftLimitsBoundTheCommand) {
  JointLimits l = wide();
  l.upper = JointVector::Constant(0.2);
  l.margin = JointVector::Constant(0.05);
  JointCommandState s;
  for (int k = 0; k < 3000; ++k) stepJointCommand(s, JointVector::Constant(1.0), limits(), l, kDt);
  EXPECT_NEAR(s.q[0], 0.15, 1e-12);
  EXPECT_EQ(s.qdot[0], 0.0);
}

}  // namespace
}  // namespace isc
