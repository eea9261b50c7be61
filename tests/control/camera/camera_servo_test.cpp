#include "control/camera/camera_servo.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "tests/support/alloc_counter.hpp"
#include "tests/support/test_data.hpp"

namespace isc {
namespace {

/// Exponential map of a twist (v, w) applied to a pose, body frame (first order is enough for FD).
Pose moveCamera(const Pose& T, const Vec6& twist, double h) {
  Pose out = T;
  const Vec3 w = twist.tail<3>() * h;
  if (w.norm() > 0) out.R = T.R * Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
  out.p = T.p + T.R * twist.head<3>() * h;
  return out;
}

FeatureSet featuresSeenFrom(const Pose& camera, const Vec3& object, const Vec3& gripper) {
  ImagePoint o, g;
  EXPECT_TRUE(projectPoint(camera.inverse() * object, 0.01, o));
  EXPECT_TRUE(projectPoint(camera.inverse() * gripper, 0.01, g));
  FeatureSet f;
  EXPECT_TRUE(computeFeatures(o, g, f));
  return f;
}

TEST(ImageFeatures, InteractionMatrixMatchesFiniteDifferencesOfTheProjection) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  constexpr double h = 1e-6;
  for (int n = 0; n < 200; ++n) {
    const Pose camera;  // identity; points in front of it
    const Vec3 object(u(rng), u(rng), 1.0 + u(rng));
    const Vec3 gripper(u(rng) + 0.2, u(rng), 0.8 + u(rng));
    const FeatureSet f = featuresSeenFrom(camera, object, gripper);
    for (int k = 0; k < 6; ++k) {
      Vec6 twist = Vec6::Zero();
      twist[k] = 1.0;
      const Vec3 sp = featuresSeenFrom(moveCamera(camera, twist, h), object, gripper).s;
      const Vec3 sm = featuresSeenFrom(moveCamera(camera, twist, -h), object, gripper).s;
      EXPECT_LT(((sp - sm) / (2 * h) - f.L.col(k)).cwiseAbs().maxCoeff(), 1e-6) << "twist axis " << k;
    }
    // The gripper point's own motion.
    for (int k = 0; k < 3; ++k) {
      Vec3 dv = Vec3::Zero();
      dv[k] = h;
      const Vec3 sp = featuresSeenFrom(camera, object, gripper + dv).s;
      const Vec3 sm = featuresSeenFrom(camera, object, gripper - dv).s;
      EXPECT_LT(((sp - sm) / (2 * h) - f.gripperMotion.col(k)).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
}

TEST(ImageFeatures, PointsBehindTheCameraAreRejected) {
  ImagePoint p;
  EXPECT_FALSE(projectPoint(Vec3(0.1, 0.0, -0.5), 0.05, p));
  EXPECT_FALSE(projectPoint(Vec3(0.1, 0.0, 0.01), 0.05, p));
  EXPECT_FALSE(projectPoint(Vec3(std::nan(""), 0.0, 1.0), 0.05, p));
}

class CameraServo : public ::testing::Test {
 protected:
  ViperModel arm = test::viper850();
  CameraServoParameters params;
  void SetUp() override {
    // Camera looking along the flange's z axis, 5 cm in front of it.
    params.flangeToCamera.p = Vec3(0.0, 0.0, 0.05);
    params.gain = 2.0;
    params.spread = 0.25;
  }
  Pose camera(const JointVector& q) const { return flangePose(arm, q) * params.flangeToCamera; }
};

TEST_F(CameraServo, CameraJacobianMatchesFiniteDifferences) {
  const JointVector q = (JointVector() << 0.2, -1.0, 2.2, 0.3, 0.9, -0.4).finished();
  LinkFrames frames;
  linkFrames(arm, q, frames);
  const Mat6 J = cameraJacobian(frames, params.flangeToCamera);
  constexpr double h = 1e-6;
  const Pose C = camera(q);
  for (int k = 0; k < 6; ++k) {
    JointVector qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    const Pose Cp = camera(qp), Cm = camera(qm);
    const Vec3 v = C.R.transpose() * (Cp.p - Cm.p) / (2 * h);
    const Mat3 W = C.R.transpose() * (Cp.R - Cm.R) / (2 * h);
    const Vec3 w(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_LT((v - J.block<3, 1>(0, k)).norm(), 1e-8);
    EXPECT_LT((w - J.block<3, 1>(3, k)).norm(), 1e-8);
  }
}

TEST_F(CameraServo, ConvergesToCentredAndSpreadFeatures) {
  JointVector q = (JointVector() << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0).finished();
  // Two points in front of the initial camera, off-centre.
  const Pose C0 = camera(q);
  const Vec3 object = C0 * Vec3(0.15, 0.05, 0.9);
  const Vec3 gripper = C0 * Vec3(0.30, -0.10, 0.8);
  constexpr double dt = 0.001;
  CameraServoOutput out;
  double initial = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const Pose C = camera(q);
    out = cameraServoStep(arm, params, q, q, C.inverse() * object, C.inverse() * gripper, Vec3::Zero(), dt);
    ASSERT_EQ(out.status, CameraServoStatus::kServoing) << k;
    if (k == 0) initial = out.error.norm();
    ASSERT_TRUE(arm.limits().containsSoft(out.qTarget));
    ASSERT_LE(out.qdot.cwiseAbs().maxCoeff(), params.maxJointSpeed + 1e-12);
    q = out.qTarget;  // perfect joint tracking
  }
  EXPECT_GT(initial, 0.1);
  EXPECT_LT(out.error.norm(), 1e-3 * initial);
}

TEST_F(CameraServo, BacksAwayFromAPointNearerThanTheViewDepthKeepingTheFeatures) {
  // GIVEN the pair seen obliquely, the gripper point nearer than min_view_depth_m (as at the
  // end of experiment 1's approach, docs/vision.md) and the object farther
  params.spread = 0.4;
  params.minViewDepth = 0.3;
  JointVector q = (JointVector() << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0).finished();
  const Pose C0 = camera(q);
  const Vec3 object = C0 * Vec3(0.05, 0.04, 0.32);
  const Vec3 gripper = C0 * Vec3(-0.02, -0.05, 0.2);
  constexpr double dt = 0.001;
  CameraServoOutput out;
  double nearest = 1.0;
  // WHEN the servo runs for 15 s with perfect joint tracking
  for (int k = 0; k < 15000; ++k) {
    const Pose C = camera(q);
    out = cameraServoStep(arm, params, q, q, C.inverse() * object, C.inverse() * gripper, Vec3::Zero(), dt);
    ASSERT_EQ(out.status, CameraServoStatus::kServoing) << k;
    ASSERT_LE(out.qdot.cwiseAbs().maxCoeff(), params.maxJointSpeed + 1e-12);
    q = out.qTarget;
    if (k > 10000) nearest = std::min({nearest, (C.inverse() * object).z(), (C.inverse() * gripper).z()});
  }
  // THEN both points stand at least the view depth away and the features still converged
  EXPECT_GT(nearest, params.minViewDepth - 2e-3);
  EXPECT_LT(out.error.norm(), 1e-3);
}

/// A position-controlled drive as the simulated cell's (docs/simulation.md): the joint
/// follows its target with a first-order lag, q' = (q_target - q) / tau.
JointVector laggingDrive(const JointVector& q, const JointVector& target, double tau, double dt) {
  return q + (1.0 - std::exp(-dt / tau)) * (target - q);
}

TEST_F(CameraServo, LaggingDrivesAchieveTheCommandedRate) {
  // GIVEN drives with the cell's 20 ms lag and features far from their goal, so that the
  // servo asks for its full joint speed for a while
  JointVector q = (JointVector() << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0).finished();
  const Pose C0 = camera(q);
  const Vec3 object = C0 * Vec3(0.25, 0.20, 0.9);
  const Vec3 gripper = C0 * Vec3(0.45, 0.05, 0.8);
  params.gain = 5.0;
  constexpr double dt = 0.001, tau = 0.02;
  JointVector qCommand = q;  // start-up: the command starts at the measured joints
  // WHEN the servo runs from its own held command, with the arm a lag behind it
  constexpr int kSettle = 100, kTicks = 300;  // 5 lags to settle, then 0.2 s measured
  JointVector qFrom = q;
  double commanded = 0.0;  // rad: path of the fastest joint's command over the window
  int fastest = 0;
  for (int k = 0; k < kTicks; ++k) {
    const Pose C = camera(q);
    const CameraServoOutput out =
        cameraServoStep(arm, params, q, qCommand, C.inverse() * object, C.inverse() * gripper, Vec3::Zero(), dt);
    ASSERT_EQ(out.status, CameraServoStatus::kServoing) << k;
    ASSERT_LE(out.qdot.cwiseAbs().maxCoeff(), params.maxJointSpeed + 1e-12);
    // The target never jumps: every step within the rate limit.
    ASSERT_LE((out.qTarget - qCommand).cwiseAbs().maxCoeff(), params.maxJointSpeed * dt * (1 + 1e-12)) << k;
    if (k == kSettle) {
      qFrom = q;
      out.qdot.cwiseAbs().maxCoeff(&fastest);
    }
    if (k >= kSettle) commanded += out.qdot[fastest] * dt;
    qCommand = out.qTarget;
    q = laggingDrive(q, qCommand, tau, dt);
  }
  // THEN the servo was saturated (a rate to achieve) and the arm achieved >= 90 % of the
  // commanded rate; integrating from the measured joints, it reaches dt/tau = 5 % of it.
  const double window = (kTicks - kSettle) * dt;
  ASSERT_GT(std::abs(commanded), 0.8 * params.maxJointSpeed * window);
  const double achieved = q[fastest] - qFrom[fastest];
  EXPECT_GE(achieved / commanded, 0.9) << "joint " << fastest + 1 << ": " << achieved / window << " rad/s of "
                                       << commanded / window << " rad/s commanded";
}

TEST_F(CameraServo, LaggingDrivesConvergeToCentredAndSpreadFeatures) {
  JointVector q = (JointVector() << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0).finished();
  const Pose C0 = camera(q);
  const Vec3 object = C0 * Vec3(0.15, 0.05, 0.9);
  const Vec3 gripper = C0 * Vec3(0.30, -0.10, 0.8);
  constexpr double dt = 0.001, tau = 0.02;
  JointVector qCommand = q;
  CameraServoOutput out;
  double initial = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const Pose C = camera(q);
    out = cameraServoStep(arm, params, q, qCommand, C.inverse() * object, C.inverse() * gripper, Vec3::Zero(), dt);
    ASSERT_EQ(out.status, CameraServoStatus::kServoing) << k;
    if (k == 0) initial = out.error.norm();
    qCommand = out.qTarget;
    q = laggingDrive(q, qCommand, tau, dt);
  }
  EXPECT_GT(initial, 0.1);
  // A loop gain of 2/s against a 20 ms lag: well damped, the error decays as without lag.
  EXPECT_LT(out.error.norm(), 1e-3 * initial);
}

TEST_F(CameraServo, FeedForwardReducesTrackingErrorOfAMovingGripper) {
  auto run = [&](bool feedForward) {
    JointVector q = (JointVector() << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0).finished();
    const Pose C0 = camera(q);
    // Start on the goal (centred, spread 0.25), so only the gripper's motion disturbs it.
    const Vec3 object = C0 * Vec3(-0.125 * 0.9, 0.0, 0.9);
    Vec3 gripper = C0 * Vec3(0.125 * 0.9, 0.0, 0.9);
    const Vec3 velocity = C0.R * Vec3(0.0, 0.05, 0.0);  // 5 cm/s across the image
    constexpr double dt = 0.001;
    double worst = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const Pose C = camera(q);
      const Vec3 vCam = feedForward ? Vec3(C.R.transpose() * velocity) : Vec3::Zero();
      const CameraServoOutput out =
          cameraServoStep(arm, params, q, q, C.inverse() * object, C.inverse() * gripper, vCam, dt);
      worst = std::max(worst, out.error.norm());
      q = out.qTarget;
      gripper += velocity * dt;
    }
    return worst;
  };
  const double without = run(false);
  const double with = run(true);
  EXPECT_GT(without, 1e-3);
  EXPECT_LT(with, 0.2 * without);
}

TEST_F(CameraServo, HoldsWhenAPointIsBehindTheCamera) {
  const JointVector q = (JointVector() << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0).finished();
  const JointVector qHeld = q + JointVector::Constant(0.005);
  const CameraServoOutput out =
      cameraServoStep(arm, params, q, qHeld, Vec3(0, 0, -1), Vec3(0.1, 0, 1), Vec3::Zero(), 0.001);
  EXPECT_EQ(out.status, CameraServoStatus::kFeaturesInvalid);
  EXPECT_EQ(out.qTarget, qHeld);  // the held command, not the lagging measurement
  EXPECT_EQ(out.qdot, JointVector::Zero());
}

TEST_F(CameraServo, NeverLeavesTheSoftLimitsStartingNearOne) {
  JointVector q = (JointVector() << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0).finished();
  q[0] = arm.limits().upper[0] - arm.limits().margin[0] - 0.01;
  const Pose C0 = camera(q);
  const Vec3 object = C0 * Vec3(-0.3, 0.0, 0.9);  // pulls joint 1 towards its upper limit
  const Vec3 gripper = C0 * Vec3(-0.1, 0.0, 0.9);
  double initial = 0.0, last = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const Pose C = camera(q);
    const CameraServoOutput out =
        cameraServoStep(arm, params, q, q, C.inverse() * object, C.inverse() * gripper, Vec3::Zero(), 0.001);
    ASSERT_TRUE(arm.limits().containsSoft(out.qTarget));
    if (k == 0) initial = out.error.norm();
    last = out.error.norm();
    q = out.qTarget;
  }
  // The joint held near its limit, the others do the task (saturation in the null space).
  EXPECT_LT(last, 0.05 * initial);
}

TEST_F(CameraServo, DoesNotAllocate) {
  const JointVector q = (JointVector() << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0).finished();
  test::NoAllocGuard guard;
  const CameraServoOutput out =
      cameraServoStep(arm, params, q, q, Vec3(0.05, 0, 0.9), Vec3(0.2, 0, 0.8), Vec3::Zero(), 0.001);
  // and with one point, then both, nearer than min_view_depth_m (the view-depth push active)
  const CameraServoOutput near1 =
      cameraServoStep(arm, params, q, q, Vec3(0.05, 0, 0.9), Vec3(0.06, 0, 0.2), Vec3::Zero(), 0.001);
  const CameraServoOutput near2 =
      cameraServoStep(arm, params, q, q, Vec3(0.05, 0, 0.25), Vec3(0.06, 0, 0.2), Vec3::Zero(), 0.001);
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_EQ(out.status, CameraServoStatus::kServoing);
  EXPECT_EQ(near1.status, CameraServoStatus::kServoing);
  EXPECT_EQ(near2.status, CameraServoStatus::kServoing);
}

TEST(CameraServoParameters, ValidateNamesTheProblem) {
  CameraServoParameters p;
  EXPECT_EQ(p.validate(), "");
  p.gain = -1.0;
  EXPECT_NE(std::string(p.validate()).find("gain"), std::string::npos);
}

}  // namespace
}  // namespace isc
