// The safety layer alone: what each fault does to the permissions, what latches, how the
// reset gesture brings the arms back, and the time, link and write supervision
// (docs/safety.md). Each test reads GIVEN / WHEN / THEN.
#include "firmware/safety/safety_supervisor.hpp"

#include <gtest/gtest.h>

#include "tests/support/test_data.hpp"

namespace isc {
namespace {

DriveStatuses all(hal::DriveStatus s) {
  DriveStatuses d;
  d.gripper.fill(s);
  d.camera.fill(s);
  return d;
}

SafetyInputs healthy(double t) {
  SafetyInputs in;
  in.t = t;
  in.hapticLinkOk = true;
  in.deadman = true;
  in.drives = all(hal::DriveStatus::kEnabled);
  in.qGripper << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0;
  in.qCamera = in.qGripper;
  in.visionAge = 0.01;
  in.hapticRoundTrip = 0.001;
  in.sinceLastTick = 0.001;
  in.targetsValid = true;
  return in;
}

class Supervisor : public ::testing::Test {
 protected:
  ViperModel arm = test::viper850();
  SafetyParameters parameters{};
  SafetySupervisor s{parameters, arm.limits(), arm.limits()};

  /// Ticks healthy inputs with the drives answering the stop sequence as CiA 402 drives do.
  void runDrivesThroughTheSequence(double from, double to, SafetyInputs base) {
    for (double t = from; t < to; t += 0.001) {
      base.t = t;
      const SafetyDecision d = s.evaluate(base);
      if (d.drives == DriveRequest::kQuickStop) base.drives = all(hal::DriveStatus::kQuickStop);
      if (d.drives == DriveRequest::kDisable) base.drives = all(hal::DriveStatus::kDisabled);
      if (d.drives == DriveRequest::kFaultReset) base.drives = all(hal::DriveStatus::kDisabled);
      if (d.drives == DriveRequest::kEnable) base.drives = all(hal::DriveStatus::kEnabled);
    }
  }
};

TEST_F(Supervisor, AllowsEverythingWhenHealthy) {
  const SafetyDecision d = s.evaluate(healthy(0.0));
  EXPECT_TRUE(d.allow.edit && d.allow.force && d.allow.moveArms && d.commandsFlow && d.forcesEnabled);
  EXPECT_EQ(d.drives, DriveRequest::kEnable);  // the first tick with valid targets enables the drives
  EXPECT_EQ(s.evaluate(healthy(0.001)).drives, DriveRequest::kNone);  // once
  EXPECT_EQ(s.activeFault(), FaultCode::kNone);
}

TEST_F(Supervisor, TheDrivesAreNotEnabledBeforeTheLoopHoldsValidTargets) {
  SafetyInputs in = healthy(0.0);
  in.targetsValid = false;
  in.drives = all(hal::DriveStatus::kDisabled);
  EXPECT_EQ(s.evaluate(in).drives, DriveRequest::kNone);
  in.targetsValid = true;
  EXPECT_EQ(s.evaluate(in).drives, DriveRequest::kEnable);
}

TEST_F(Supervisor, StaleVisionFreezesEditsOnly) {
  SafetyInputs in = healthy(0.0);
  in.visionAge = 0.2;
  const SafetyDecision d = s.evaluate(in);
  EXPECT_FALSE(d.allow.edit);
  EXPECT_TRUE(d.allow.force && d.allow.moveArms);
  EXPECT_EQ(s.activeFault(), FaultCode::kVisionStale);
}

TEST_F(Supervisor, ReleasedDeadmanZeroesForceAndHoldsTheSlave) {
  SafetyInputs in = healthy(0.0);
  in.deadman = false;
  const SafetyDecision d = s.evaluate(in);
  EXPECT_FALSE(d.allow.force || d.allow.moveArms || d.allow.edit || d.forcesEnabled);
  EXPECT_EQ(s.state(), SafetyState::kNormal);  // not latched: pressing again resumes
  EXPECT_TRUE(s.evaluate(healthy(0.001)).allow.force);
}

TEST_F(Supervisor, ALatchedStopQuickStopsTheDrivesAndNeedsTheResetGesture) {
  SafetyInputs in = healthy(0.0);
  in.visionAge = 0.6;  // vision lost: category 2
  SafetyDecision d = s.evaluate(in);
  EXPECT_TRUE(s.stopFiredThisTick());
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
  EXPECT_EQ(d.drives, DriveRequest::kQuickStop);
  EXPECT_FALSE(d.commandsFlow || d.forcesEnabled);
  in.drives = all(hal::DriveStatus::kQuickStop);
  in.t = 0.001;
  s.evaluate(in);
  EXPECT_EQ(s.stopPhase(), StopPhase::kHolding);  // acknowledged: held, powered
  in = healthy(0.002);                              // vision back: still stopped
  in.drives = all(hal::DriveStatus::kQuickStop);
  EXPECT_FALSE(s.evaluate(in).allow.moveArms);
  in.deadman = false;
  in.t = 0.003;
  s.evaluate(in);
  in.deadman = true;  // pressed again: fault reset, enable, running
  runDrivesThroughTheSequence(0.004, 0.02, in);
  EXPECT_EQ(s.state(), SafetyState::kNormal);
  EXPECT_EQ(s.stopPhase(), StopPhase::kRunning);
  ASSERT_GE(s.faultCount(), 1);
  EXPECT_EQ(s.fault(0).code, FaultCode::kVisionLost);
  EXPECT_EQ(s.fault(0).t, 0.0);
}

TEST_F(Supervisor, TheEStopDisablesTheDrivesAfterTheQuickStop) {
  SafetyInputs in = healthy(0.0);
  in.estop = true;
  EXPECT_EQ(s.evaluate(in).drives, DriveRequest::kQuickStop);
  in.drives = all(hal::DriveStatus::kQuickStop);
  in.t = 0.001;
  EXPECT_EQ(s.evaluate(in).drives, DriveRequest::kDisable);  // category 1
  in.drives = all(hal::DriveStatus::kDisabled);
  in.t = 0.002;
  s.evaluate(in);
  EXPECT_EQ(s.stopPhase(), StopPhase::kStopped);
  EXPECT_EQ(s.latchedCause(), FaultCode::kEStop);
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

TEST_F(Supervisor, OneStallLongerThanTheBoundIsASafeStop) {
  SafetyInputs in = healthy(0.0);
  in.sinceLastTick = parameters.stallLimit;  // at the bound: fine
  s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kNormal);
  in.sinceLastTick = 0.3;  // a 300 ms SIGSTOP: one late tick, 300 periods
  in.t = 0.301;
  s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
  EXPECT_EQ(s.latchedCause(), FaultCode::kLoopStall);
}

TEST_F(Supervisor, AHapticLinkLossLatchesOnceItLastsBecauseAnEStopMayHaveGoneUnseen) {
  SafetyInputs in = healthy(0.0);
  in.hapticLinkOk = false;
  for (double t = 0.0; t < parameters.hapticLossStopAfter - 0.0015; t += 0.001) {
    in.t = t;
    const SafetyDecision d = s.evaluate(in);
    EXPECT_FALSE(d.allow.force || d.allow.moveArms);
  }
  EXPECT_EQ(s.state(), SafetyState::kNormal);  // a short loss holds, and resumes by itself
  EXPECT_TRUE(s.evaluate(healthy(0.1)).allow.moveArms);
  for (double t = 0.2; t < 0.2 + parameters.hapticLossStopAfter + 0.002; t += 0.001) {
    in.t = t;
    s.evaluate(in);
  }
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
  EXPECT_EQ(s.latchedCause(), FaultCode::kHapticLinkLost);
}

TEST_F(Supervisor, ALongRoundTripZeroesTheForceAndHoldsTheSlave) {
  SafetyInputs in = healthy(0.0);
  in.hapticRoundTrip = parameters.maxHapticRoundTrip * 1.5;
  const SafetyDecision d = s.evaluate(in);
  EXPECT_FALSE(d.allow.force || d.forcesEnabled || d.allow.moveArms);
  EXPECT_EQ(s.activeFault(), FaultCode::kHapticDelay);
  EXPECT_EQ(s.state(), SafetyState::kNormal);
}

/// A drive link's round trip (joint UDP) beyond max_drive_round_trip_ms is its own fault and a
/// latched protective stop; an unknown one (< 0, CAN) and one at the bound are not.
TEST_F(Supervisor, ADriveLinksLongRoundTripIsASafeStopWithItsOwnCode) {
  SafetyInputs in = healthy(0.0);
  in.driveRoundTrip = -1.0;
  s.evaluate(in);
  in.t = 0.001;
  in.driveRoundTrip = parameters.maxDriveRoundTrip;
  s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kNormal);
  EXPECT_FALSE(s.everRaised(FaultCode::kDriveDelay));
  in.t = 0.002;
  in.driveRoundTrip = parameters.maxDriveRoundTrip * 1.5;
  const SafetyDecision d = s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
  EXPECT_EQ(s.latchedCause(), FaultCode::kDriveDelay);
  EXPECT_EQ(d.drives, DriveRequest::kQuickStop);
  EXPECT_FALSE(d.forcesEnabled || d.allow.moveArms);
  EXPECT_STREQ(faultName(FaultCode::kDriveDelay), "drive_delay");
  // It latches: the delay gone, the stop holds until the reset gesture.
  in.t = 0.003;
  in.driveRoundTrip = 0.001;
  s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
}

TEST_F(Supervisor, AFailedWriteIsAFaultAndAPersistentOneASafeStop) {
  SafetyInputs in = healthy(0.0);
  in.consecutiveWriteFailures = 1;
  s.evaluate(in);
  EXPECT_EQ(s.activeFault(), FaultCode::kWriteFailed);
  EXPECT_EQ(s.state(), SafetyState::kNormal);
  in.consecutiveWriteFailures = parameters.writeFailureLimit;
  in.t = 0.003;
  s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
  EXPECT_EQ(s.latchedCause(), FaultCode::kWriteFailed);
}

TEST_F(Supervisor, DrivesNotHeardFromYetAreNotLostDuringStartUpButAreAfterwards) {
  SafetyInputs in = healthy(0.0);
  in.drives = all(hal::DriveStatus::kLinkLost);
  s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kNormal);  // booting nodes, first datagrams not there yet
  in.t = 2.5;
  s.evaluate(in);
  EXPECT_EQ(s.state(), SafetyState::kSafeStop);
  EXPECT_EQ(s.latchedCause(), FaultCode::kDriveLinkLost);
}

TEST_F(Supervisor, VisionTimestampAndTrustProblemsAreReported) {
  SafetyInputs in = healthy(0.0);
  in.visionBadTimestamp = true;
  s.evaluate(in);
  EXPECT_EQ(s.activeFault(), FaultCode::kVisionBadTimestamp);
  in = healthy(0.001);
  in.visionUntrusted = true;
  s.evaluate(in);
  EXPECT_EQ(s.activeFault(), FaultCode::kVisionUntrusted);
}

TEST_F(Supervisor, ShutdownRunsCategoryOneAndIsFinal) {
  s.evaluate(healthy(0.0));
  s.requestShutdown(0.001);
  SafetyInputs in = healthy(0.001);
  EXPECT_EQ(s.evaluate(in).drives, DriveRequest::kQuickStop);
  in.drives = all(hal::DriveStatus::kQuickStop);
  in.t = 0.002;
  EXPECT_EQ(s.evaluate(in).drives, DriveRequest::kDisable);
  in.drives = all(hal::DriveStatus::kDisabled);
  in.t = 0.003;
  const SafetyDecision d = s.evaluate(in);
  EXPECT_TRUE(s.shutdownComplete());
  EXPECT_FALSE(d.forcesEnabled || d.commandsFlow);
  EXPECT_EQ(s.faultCount(), 0);  // a shutdown is not a fault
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
  s.guardOutputs(out, previous, previous, JointVector::Constant(0.001), MasterVector::Constant(30.0), true);
  EXPECT_EQ(out.qGripperCommand, previous);
  EXPECT_NEAR(out.qCameraCommand[1], previous[1] + 0.001, 1e-15);
  EXPECT_EQ(out.tau, MasterVector::Zero());
  EXPECT_EQ(s.activeFault(), FaultCode::kOutputRejected);
}

TEST_F(Supervisor, WhileTheDrivesDoNotFollowAHeldTargetIsNoRejection) {
  SafetyInputs in = healthy(0.0);
  in.visionAge = 0.6;
  s.evaluate(in);  // stopping: the loop holds the measured joints
  ControllerOutputs out;
  const JointVector previous = healthy(0.0).qGripper;
  out.qGripperCommand = previous;
  out.qGripperCommand[1] += 0.05;  // the measured joint, a following error away from the last target
  out.qCameraCommand = previous;
  s.guardOutputs(out, previous, previous, JointVector::Constant(0.001), MasterVector::Constant(30.0), false);
  EXPECT_EQ(out.qGripperCommand[1], previous[1] + 0.05);
  EXPECT_EQ(s.activeFault(), FaultCode::kVisionLost);
  for (int i = 0; i < s.faultCount(); ++i) EXPECT_NE(s.fault(i).code, FaultCode::kOutputRejected);
}

TEST_F(Supervisor, ARejectionLastingManyTicksIsLoggedOnceAndKeepsTheStopsCause) {
  SafetyInputs stopped = healthy(0.0);
  stopped.estop = true;
  s.evaluate(stopped);
  const JointVector previous = healthy(0.0).qGripper;
  for (int k = 1; k <= 200; ++k) {
    stopped.t = k * 0.001;
    s.evaluate(stopped);
    ControllerOutputs out;
    out.qGripperCommand = previous;
    out.qCameraCommand = previous;
    out.qCameraCommand[1] = std::nan("");  // rejected on every tick
    s.guardOutputs(out, previous, previous, JointVector::Constant(0.001), MasterVector::Constant(30.0), false);
  }
  ASSERT_EQ(s.faultCount(), 2);
  EXPECT_EQ(s.fault(0).code, FaultCode::kEStop);
  EXPECT_EQ(s.fault(1).code, FaultCode::kOutputRejected);
  EXPECT_EQ(s.droppedFaults(), 0);
}

}  // namespace
}  // namespace isc
