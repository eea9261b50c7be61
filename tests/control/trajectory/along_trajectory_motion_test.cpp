#include "control/trajectory/along_trajectory_motion.hpp"

#include <gtest/gtest.h>

#include <random>

#include "control/trajectory/initial_trajectory.hpp"
#include "tests/support/random_trajectory.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

constexpr double kDt = 1e-3;

TEST(AlongTrajectoryMotion, StaysInRangeAndRespectsSpeedAndAccelerationLimits) {
  std::mt19937_64 rng(91);
  TrajectoryParameters params;
  for (int trial = 0; trial < 20; ++trial) {
    const Trajectory t = test::randomTrajectory(rng, 10, 0.3);
    AlongTrajectoryMotion motion(params, std::uniform_real_distribution<double>(0.0, 1.0)(rng));
    double lambda = 0.0;
    double previousSpeed = 0.0;
    for (int tick = 0; tick < 4000; ++tick) {
      if (tick % 250 == 0) lambda = std::uniform_real_distribution<double>(-1.5, 1.5)(rng);
      const double u0 = motion.u();
      const Vec3 x0 = t.pose(u0).p;
      const Quat q0 = t.orientation().orientation(u0);
      const double u1 = motion.step(t, lambda, false, kDt);
      ASSERT_GE(u1, 0.0);
      ASSERT_LE(u1, 1.0);
      const double speed = (t.pose(u1).p - x0).norm() / kDt;
      const double turnRate = test::rotationBetween(t.orientation().orientation(u1), q0).norm() / kDt;
      EXPECT_LE(speed, params.maxSpeed * (1 + 1e-3)) << tick;
      EXPECT_LE(turnRate, params.maxAngularSpeed * (1 + 1e-3)) << tick;
      const bool atEnd = u1 == 0.0 || u1 == 1.0;
      if (!atEnd) {
        EXPECT_LE(std::abs(motion.speed() - previousSpeed), params.maxAcceleration * kDt * (1 + 1e-9)) << tick;
      }
      previousSpeed = motion.speed();
    }
  }
}

TEST(AlongTrajectoryMotion, ReachesTheEndsAndStopsThere) {
  TrajectoryParameters params;
  Pose start;
  start.p = Vec3(0.3, 0.0, 0.1);
  const Trajectory t = initialTrajectory(start, params);
  const double length = (t.pose(1.0).p - t.pose(0.0).p).norm();
  AlongTrajectoryMotion motion(params, 0.0);
  const double turn = test::rotationBetween(t.orientation().orientation(1.0), t.orientation().orientation(0.0)).norm();
  // The initial trajectory runs at constant speed and turn rate in u, so the slower of the two
  // limits sets the time: at most that plus the time to accelerate, plus a margin.
  const double cruise = std::max(length / params.maxSpeed, turn / params.maxAngularSpeed);
  const int ticks = static_cast<int>((cruise + params.maxSpeed / params.maxAcceleration) / kDt) + 10;
  for (int tick = 0; tick < ticks; ++tick) motion.step(t, 1.0, false, kDt);
  EXPECT_EQ(motion.u(), 1.0);
  EXPECT_EQ(motion.speed(), 0.0);
  motion.step(t, 1.0, false, kDt);
  EXPECT_EQ(motion.u(), 1.0);
  for (int tick = 0; tick < ticks; ++tick) motion.step(t, -2.0, false, kDt);
  EXPECT_EQ(motion.u(), 0.0);
}

TEST(AlongTrajectoryMotion, IsHeldWhileTheCorrectionIsActive) {
  TrajectoryParameters params;
  Pose start;
  start.p = Vec3(0.3, 0.0, 0.1);
  const Trajectory t = initialTrajectory(start, params);
  AlongTrajectoryMotion motion(params, 0.4);
  for (int tick = 0; tick < 100; ++tick) motion.step(t, 1.0, false, kDt);
  const double u = motion.u();
  EXPECT_GT(u, 0.4);
  for (int tick = 0; tick < 100; ++tick) {
    EXPECT_EQ(motion.step(t, 1.0, true, kDt), u);
    EXPECT_EQ(motion.parameterRate(), 0.0);
  }
  // Released, it starts again from rest under the acceleration limit.
  motion.step(t, 1.0, false, kDt);
  EXPECT_LE(motion.speed(), params.maxAcceleration * kDt * (1 + 1e-9));
  EXPECT_GT(motion.u(), u);
}

TEST(AlongTrajectoryMotion, TurningOnTheSpotIsBoundedByTheAngularSpeed) {
  TrajectoryParameters params;
  std::array<Vec3, 6> x;
  x.fill(Vec3(0.2, 0.1, 0.3));
  std::array<Quat, 6> p;
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = so3Exp(0.3 * static_cast<double>(i) * Vec3::UnitZ());
  Trajectory t(6);
  ASSERT_TRUE(t.setControlPoints(x, p));
  AlongTrajectoryMotion motion(params, 0.0);
  for (int tick = 0; tick < 500; ++tick) {
    const double u0 = motion.u();
    const Quat q0 = t.orientation().orientation(u0);
    motion.step(t, 1.0, false, kDt);
    const double turnRate = test::rotationBetween(t.orientation().orientation(motion.u()), q0).norm() / kDt;
    EXPECT_LE(turnRate, params.maxAngularSpeed * (1 + 1e-3));
  }
  EXPECT_GT(motion.u(), 0.0);
  EXPECT_LT(motion.u(), 1.0);
}

TEST(AlongTrajectoryMotion, IgnoresBadInputsAndNeverAllocates) {
  std::mt19937_64 rng(92);
  TrajectoryParameters params;
  const Trajectory t = test::randomTrajectory(rng, 16);
  AlongTrajectoryMotion motion(params, 0.5);
  EXPECT_EQ(motion.step(t, 1.0, false, std::nan("")), 0.5);
  EXPECT_EQ(motion.step(t, 1.0, false, -1e-3), 0.5);
  EXPECT_EQ(motion.step(t, std::nan(""), false, kDt), 0.5);
  test::NoAllocGuard guard;
  for (int tick = 0; tick < 1000; ++tick) motion.step(t, 0.7, tick % 7 == 0, kDt);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_GT(motion.u(), 0.5);
}

}  // namespace
}  // namespace isc
