#include "firmware/safety/safety_supervisor.hpp"

#include <gtest/gtest.h>

#include "tests/support/test_data.hpp"

namespace isc {
namespace {

SafetyInputs healthy(double t) {
  SafetyInputs in;
  in.t = t;
  in.hapticLinkOk = true;
  in.deadman = true;
  in.drivesEnabled = true;
  in.qGripper << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0;
  in.qCamera = in.qGripper;
  in.visionAge = 0.01;
  return in;
}

class Supervisor : public ::testing::Test {
 protected:
  ViperModel arm = test::viper850();
  SafetySupervisor s{SafetyParameters{}, arm.limits(), arm.limits()};
};

TEST_F(Supervisor, AllowsEverythingWhenHealthy) {
  const ControllerPermissions p = s.evaluate(healthy(0.0));
  EXPECT_TRUE(p.edit && p.force && p.moveArms);
  EXPECT_EQ(s.activeFault(), FaultCode::kNone);
}

TEST_F(Supervisor, StaleVisionFreezesEditsOnly) {
  SafetyInputs in = healthy(0.0);
  in.visionAge = 0.2;
  const ControllerPermissions p = s.evaluate(in);
  EXPECT_FALSE(p.edit);
  EXPECT_TRUE(p.force && p.moveArms);
  EXPECT_EQ(s.activeFault(), FaultCode::kVisionStale);
}

TEST_F(Supervisor, ReleasedDeadmanZeroesForceAndHoldsTheSlave) {
  SafetyInputs in = healthy(0.0);
  in.deadman = false;
  const ControllerPermissions p = s.evaluate(in);
  EXPECT_FALSE(p.force || p.moveArms || p.edit);
  EXPECT_EQ(s.state(), SafetyState::kNormal);  // not latched: pressing again resumes
  EXPECT_TRUE(s.evaluate(healthy(0.001)).force);
}

TEST_F(Supervisor, LatchedFaultsNeedTheResetGesture) {
  SafetyInputs in = healthy(0.0);
  in.estop = true;
  s.evaluate(in);
  EXPECT_TRUE(s.stopFiredThisTick());
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
  EXPECT_FALSE(s.evaluate(healthy(0.001)).moveArms);  // e-stop released: still stopped
  SafetyInputs released = healthy(0.002);
  released.deadman = false;
  s.evaluate(released);
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
  s.evaluate(healthy(0.003));  // pressed again
  EXPECT_EQ(s.state(), SafetyState::kNormal);
  ASSERT_GE(s.faultCount(), 2);
  EXPECT_EQ(s.fault(0).code, FaultCode::kEStop);
  EXPECT_EQ(s.fault(0).t, 0.0);
}

TEST_F(Supervisor, FollowingErrorIsADriveFault) {
  SafetyInputs in = healthy(0.0);
  in.commandsValid = true;
  in.qGripperCommanded = in.qGripper;
  in.qCameraCommanded = in.qCamera;
  in.qGripperCommanded[2] += 0.2;
  s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
  EXPECT_EQ(s.activeFault(), FaultCode::kDriveFault);
}

TEST_F(Supervisor, ConsecutiveDeadlineMissesTripASafeStop) {
  SafetyInputs in = healthy(0.0);
  in.consecutiveDeadlineMisses = 4;
  s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kNormal);
  in.consecutiveDeadlineMisses = 5;
  s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
  EXPECT_EQ(s.activeFault(), FaultCode::kDeadlineMisses);
}

TEST_F(Supervisor, OutputGuardHoldsNanAndClampsJumps) {
  s.evaluate(healthy(0.0));
  ControllerOutputs out;
  const JointVector previous = healthy(0.0).qGripper;
  out.qGripperCommand = previous;
  out.qGripperCommand[0] = std::nan("");
  out.qCameraCommand = previous;
  out.qCameraCommand[1] += 0.5;  // a jump
  out.tau << 100.0, 0.0, std::nan(""), 0.0;
  s.guardOutputs(out, previous, previous, JointVector::Constant(0.001), MasterVector::Constant(30.0));
  EXPECT_EQ(out.qGripperCommand, previous);
  EXPECT_NEAR(out.qCameraCommand[1], previous[1] + 0.001, 1e-15);
  EXPECT_EQ(out.tau, MasterVector::Zero());
  EXPECT_EQ(s.activeFault(), FaultCode::kOutputRejected);
}

TEST_F(Supervisor, ARejectionLastingManyTicksIsLoggedOnceAndKeepsTheStopsCause) {
  SafetyInputs stopped = healthy(0.0);
  stopped.estop = true;
  s.evaluate(stopped);
  const JointVector previous = healthy(0.0).qGripper;
  for (int k = 1; k <= 200; ++k) {
    s.evaluate(stopped);
    ControllerOutputs out;
    out.qGripperCommand = previous;
    out.qCameraCommand = previous;
    out.qCameraCommand[1] += 0.5;  // rejected on every tick
    s.guardOutputs(out, previous, previous, JointVector::Constant(0.001), MasterVector::Constant(30.0));
  }
  ASSERT_EQ(s.faultCount(), 2);
  EXPECT_EQ(s.fault(0).code, FaultCode::kEStop);
  EXPECT_EQ(s.fault(1).code, FaultCode::kOutputRejected);
  EXPECT_EQ(s.droppedFaults(), 0);
}

}  // namespace
}  // namespace isc
