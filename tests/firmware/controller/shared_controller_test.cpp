// The control law of one tick, called directly (firmware/controller/shared_controller.hpp):
// no loop, no HAL, no threads. A small lock-step bench stands in for the cell: the drives
// follow their command exactly, the camera sees the true poses, and the handle is wherever the
// test puts it. What the safety layer decides arrives as ControllerPermissions; with the
// deadman released it allows nothing (SafetySupervisor: force, moveArms and edit all need the
// operator present).
#include "firmware/controller/shared_controller.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "control/robot/viper_kinematics.hpp"
#include "firmware/config/system_config.hpp"

namespace isc {
namespace {

constexpr ControllerPermissions kDeadmanReleased{false, false, false};
constexpr ControllerPermissions kDeadmanPressed{true, true, true};

/// The cell around one controller, advanced tick by tick with the same arithmetic every run.
class Bench {
 public:
  explicit Bench(const SystemConfig& config)
      : c_(config.controller), baseToObject_(config.sim.baseToObject), controller_(c_) {
    in_.qGripper = config.sim.gripperQ0;
    in_.qCamera = config.sim.cameraQ0;
    controller_.reset(in_.qGripper, in_.qCamera, in_.y);
  }

  /// One tick at t = k T with the handle at y; vision every `visionEvery` ticks.
  const ControllerOutputs& tick(const MasterVector& y, ControllerPermissions allow, int visionEvery = 33) {
    in_.t = static_cast<double>(k_) * c_.period;
    in_.y = y;
    in_.allow = allow;
    in_.visionNew = k_ % visionEvery == 0;
    if (in_.visionNew) {
      // The true poses in the camera frame, captured now: the estimator's bT_g · cT_g⁻¹ · cT_o
      // gives back bT_o whatever the camera's pose.
      const Pose baseToCamera = c_.cameraArmBase * flangePose(*c_.cameraArm, in_.qCamera) * c_.cameraServo.flangeToCamera;
      const Pose baseToGripper = flangePose(*c_.gripperArm, in_.qGripper) * c_.corrector.flangeToGripper;
      in_.cTo = baseToCamera.inverse() * baseToObject_;
      in_.cTg = baseToCamera.inverse() * baseToGripper;
      in_.visionCaptureT = in_.t;
      in_.visionUsable = true;
    }
    controller_.step(in_, out_);
    in_.qGripper = out_.qGripperCommand;  // ideal drives: at the commanded joints by the next tick
    in_.qCamera = out_.qCameraCommand;
    ++k_;
    return out_;
  }

  /// Ticks with the handle at rest and the deadman pressed until the first estimate is made
  /// (settle_frames frames) and the trajectory planned.
  void untilRunning() {
    for (int k = 0; k < 2000 && controller_.phase() != ControllerPhase::kRunning; ++k) tick(MasterVector::Zero(), kDeadmanPressed);
    ASSERT_EQ(controller_.phase(), ControllerPhase::kRunning);
  }

  /// One tick with inputs the test wrote itself (the bench's state stays as it was).
  const ControllerOutputs& step(const ControllerInputs& in) {
    controller_.step(in, out_);
    return out_;
  }

  const ControllerInputs& inputs() const { return in_; }
  const SharedController& controller() const { return controller_; }

 private:
  ControllerConfig c_;
  Pose baseToObject_;
  SharedController controller_;
  ControllerInputs in_;
  ControllerOutputs out_;
  long k_ = 0;
};

/// The handle turned about the fourth DOF: λ_u = k_u y_4, motion along the trajectory.
MasterVector alongHandle(double rad) { return (MasterVector() << 0.0, 0.0, 0.0, rad).finished(); }

TEST(SharedController, GivenTheDeadmanReleasedThenATickMovesNothingAndRendersNoForce) {
  Bench bench(defaultSystemConfig());
  bench.untilRunning();
  const JointVector qGripper = bench.inputs().qGripper;
  const JointVector qCamera = bench.inputs().qCamera;
  const double u = bench.controller().telemetry().u;
  // WHEN the handle is pushed off centre and turned, but the deadman is released
  for (int k = 0; k < 500; ++k) {
    const ControllerOutputs& out = bench.tick((MasterVector() << 0.03, -0.02, 0.01, 0.4).finished(), kDeadmanReleased);
    // THEN no force, and both arms' commands stay where they were
    ASSERT_EQ(out.tau, MasterVector::Zero()) << "tick " << k;
    ASSERT_EQ(out.qGripperCommand, qGripper) << "tick " << k;
    ASSERT_EQ(out.qCameraCommand, qCamera) << "tick " << k;
  }
  EXPECT_EQ(bench.controller().telemetry().u, u);
}

TEST(SharedController, GivenTheDeadmanPressedAndATurnedHandleThenUAdvancesAndTheGripperMovesContinuously) {
  const SystemConfig config = defaultSystemConfig();
  const ControllerConfig& c = config.controller;
  Bench bench(config);
  bench.untilRunning();
  double u = bench.controller().telemetry().u;
  const double u0 = u;
  Pose grip = bench.controller().telemetry().gripInObject;
  JointVector q = bench.inputs().qGripper;
  // Rate limits of the joint command (per tick), and a bound on how far oT_g(u) may move in one
  // tick: far below any jump, far above what 3 s along a grasp of a few cm asks for.
  const JointVector maxStep = c.gripperCommand.maxVelocity * c.period * (1.0 + 1e-9);
  constexpr double kMaxGripStep = 1e-3;  // m per tick
  for (int k = 0; k < 3000; ++k) {
    const ControllerOutputs& out = bench.tick(alongHandle(0.5), kDeadmanPressed);
    const ControllerTelemetry& t = bench.controller().telemetry();
    ASSERT_TRUE(out.tau.allFinite()) << "tick " << k;
    ASSERT_GE(t.u, u) << "tick " << k;  // u never goes back under a forward command
    ASSERT_LE((t.gripInObject.p - grip.p).norm(), kMaxGripStep) << "tick " << k;
    ASSERT_TRUE(((out.qGripperCommand - q).cwiseAbs().array() <= maxStep.array()).all()) << "tick " << k;
    u = t.u;
    grip = t.gripInObject;
    q = out.qGripperCommand;
  }
  EXPECT_GT(u, u0 + 0.05);  // it did go along the trajectory
  EXPECT_GT((bench.inputs().qGripper - config.sim.gripperQ0).norm(), 1e-3);  // and the arm followed
}

TEST(SharedController, GivenANonFiniteHandlePositionThenNoForceNoOperatorMotionAndItRecovers) {
  Bench bench(defaultSystemConfig());
  bench.untilRunning();
  for (int k = 0; k < 200; ++k) bench.tick(alongHandle(0.5), kDeadmanPressed);
  const double u = bench.controller().telemetry().u;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // WHEN the device reports NaN (a guard upstream should not let it through; the step holds anyway)
  const ControllerOutputs& out = bench.tick(MasterVector::Constant(nan), kDeadmanPressed);
  // THEN no force, no operator command, and every output finite
  EXPECT_EQ(out.tau, MasterVector::Zero());
  EXPECT_EQ(bench.controller().telemetry().lambda_u, 0.0);
  EXPECT_EQ(bench.controller().telemetry().lambda, Vec3::Zero());
  EXPECT_LE(bench.controller().telemetry().u, u + 1e-3);  // λ_u = 0: at most the settling of the last tick
  EXPECT_TRUE(out.qGripperCommand.allFinite());
  EXPECT_TRUE(out.qCameraCommand.allFinite());
  EXPECT_TRUE(out.psi.allFinite());
  EXPECT_TRUE(std::isfinite(bench.controller().telemetry().tank));
  // and with a finite handle again, forces and motion come back finite
  for (int k = 0; k < 10; ++k) {
    const ControllerOutputs& next = bench.tick(alongHandle(0.5), kDeadmanPressed);
    ASSERT_TRUE(next.tau.allFinite()) << "tick " << k;
    ASSERT_TRUE(next.qGripperCommand.allFinite()) << "tick " << k;
  }
}

TEST(SharedController, GivenANonFiniteVisionSampleThenItIsRejectedAndTheEstimateHeld) {
  Bench bench(defaultSystemConfig());
  bench.untilRunning();
  const ControllerTelemetry& t = bench.controller().telemetry();
  const int rejected = t.rejectedVisionJumps;
  const Pose estimate = t.baseToObject;
  // WHEN a sample flagged new carries a NaN object position
  ControllerInputs in = bench.inputs();
  in.t += defaultSystemConfig().controller.period;
  in.visionNew = true;
  in.visionCaptureT = in.t;
  in.cTo.p.setConstant(std::numeric_limits<double>::quiet_NaN());
  in.allow = kDeadmanPressed;
  const ControllerOutputs& out = bench.step(in);
  // THEN it is counted as rejected and the estimate only goes on filtering towards its held
  // target (within what one tick moves it)
  EXPECT_EQ(t.rejectedVisionJumps, rejected + 1);
  EXPECT_TRUE(t.baseToObject.p.allFinite());
  EXPECT_LE((t.baseToObject.p - estimate.p).norm(), 1e-4);
  EXPECT_TRUE(out.tau.allFinite());
  EXPECT_TRUE(out.qGripperCommand.allFinite());
  EXPECT_TRUE(out.qCameraCommand.allFinite());
}

TEST(SharedController, TwoControllersGivenTheSameInputsGiveBitIdenticalOutputs) {
  const SystemConfig config = defaultSystemConfig();
  Bench a(config), b(config);
  for (int k = 0; k < 1500; ++k) {
    // The handle wanders, and the deadman is released for a while in the middle.
    const double s = 1e-3 * k;
    const MasterVector y = (MasterVector() << 0.02 * std::sin(3.0 * s), 0.01 * std::cos(2.0 * s), 0.0, 0.4).finished();
    const ControllerPermissions allow = (k > 700 && k < 900) ? kDeadmanReleased : kDeadmanPressed;
    const ControllerOutputs& oa = a.tick(y, allow);
    const ControllerOutputs& ob = b.tick(y, allow);
    ASSERT_EQ(std::memcmp(oa.tau.data(), ob.tau.data(), sizeof(double) * kMasterDofs), 0) << "tick " << k;
    ASSERT_EQ(std::memcmp(oa.psi.data(), ob.psi.data(), sizeof(double) * kMasterDofs), 0) << "tick " << k;
    ASSERT_EQ(std::memcmp(oa.qGripperCommand.data(), ob.qGripperCommand.data(), sizeof(double) * 6), 0) << "tick " << k;
    ASSERT_EQ(std::memcmp(oa.qCameraCommand.data(), ob.qCameraCommand.data(), sizeof(double) * 6), 0) << "tick " << k;
    const ControllerTelemetry& ta = a.controller().telemetry();
    const ControllerTelemetry& tb = b.controller().telemetry();
    ASSERT_EQ(std::memcmp(&ta.u, &tb.u, sizeof(double)), 0) << "tick " << k;
    ASSERT_EQ(std::memcmp(&ta.tank, &tb.tank, sizeof(double)), 0) << "tick " << k;
    ASSERT_EQ(ta.correctorPasses, tb.correctorPasses) << "tick " << k;
  }
  EXPECT_EQ(a.controller().phase(), ControllerPhase::kRunning);
}

}  // namespace
}  // namespace isc
