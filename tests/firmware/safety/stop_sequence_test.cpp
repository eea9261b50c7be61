// The stop sequence alone: what it asks of the drives tick by tick, what counts as an
// acknowledgement, and that every wait is bounded (docs/safety.md, "Stopping").
#include "firmware/safety/stop_sequence.hpp"

#include <gtest/gtest.h>

namespace isc {
namespace {

DriveStatuses all(hal::DriveStatus s) {
  DriveStatuses d;
  d.gripper.fill(s);
  d.camera.fill(s);
  return d;
}

constexpr double kT = 0.001;

TEST(StopSequence, ShutdownAsksQuickStopThenDisableAndWaitsForEachAcknowledgement) {
  StopSequence seq({0.1, 0.1});
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kDisabled), 0.0, true), DriveRequest::kEnable);
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kEnabled), kT, true), DriveRequest::kNone);
  seq.shutdown(2 * kT);
  EXPECT_FALSE(seq.forcesAllowed());
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kEnabled), 2 * kT, true), DriveRequest::kQuickStop);
  // Not acknowledged yet (one drive still enabled): waits, asks nothing new.
  DriveStatuses some = all(hal::DriveStatus::kQuickStop);
  some.camera[3] = hal::DriveStatus::kEnabled;
  EXPECT_EQ(seq.step(some, 3 * kT, true), DriveRequest::kNone);
  EXPECT_EQ(seq.phase(), StopPhase::kQuickStopping);
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kQuickStop), 4 * kT, true), DriveRequest::kDisable);
  EXPECT_EQ(seq.phase(), StopPhase::kDisabling);
  EXPECT_FALSE(seq.shutdownComplete());
  seq.step(all(hal::DriveStatus::kDisabled), 5 * kT, true);
  EXPECT_TRUE(seq.shutdownComplete());
  EXPECT_FALSE(seq.lastWaitTimedOut());
}

TEST(StopSequence, ASilentDriveDoesNotHoldTheShutdownForEver) {
  StopSequence seq({0.05, 0.02});
  seq.shutdown(0.0);
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kLinkLost), 0.0, true), DriveRequest::kQuickStop);
  double t = kT;
  for (; t < 0.2 && seq.phase() == StopPhase::kQuickStopping; t += kT) seq.step(all(hal::DriveStatus::kLinkLost), t, true);
  EXPECT_NEAR(t, 0.05, 2 * kT);  // the quick-stop wait, then on to disable
  for (; t < 0.2 && !seq.shutdownComplete(); t += kT) seq.step(all(hal::DriveStatus::kLinkLost), t, true);
  EXPECT_TRUE(seq.shutdownComplete());
  EXPECT_NEAR(t, 0.07, 3 * kT);
  EXPECT_TRUE(seq.lastWaitTimedOut());
}

TEST(StopSequence, AProtectiveStopHoldsPoweredAndRecoversThroughAFaultReset) {
  StopSequence seq({0.1, 0.1});
  seq.step(all(hal::DriveStatus::kDisabled), 0.0, true);
  seq.protectiveStop(kT);
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kEnabled), kT, true), DriveRequest::kQuickStop);
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kFault), 2 * kT, true), DriveRequest::kNone);  // a faulted drive stopped too
  EXPECT_EQ(seq.phase(), StopPhase::kHolding);
  seq.recover(3 * kT);
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kFault), 3 * kT, true), DriveRequest::kFaultReset);
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kFault), 4 * kT, true), DriveRequest::kNone);  // resetting
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kDisabled), 5 * kT, true), DriveRequest::kEnable);
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kDisabled), 6 * kT, true), DriveRequest::kNone);
  seq.step(all(hal::DriveStatus::kEnabled), 7 * kT, true);
  EXPECT_EQ(seq.phase(), StopPhase::kRunning);
  EXPECT_TRUE(seq.commandsFlow());
}

TEST(StopSequence, AnEStopDuringAHeldStopEscalatesToDisable) {
  StopSequence seq({0.1, 0.1});
  seq.protectiveStop(0.0);
  seq.step(all(hal::DriveStatus::kEnabled), 0.0, true);
  seq.step(all(hal::DriveStatus::kQuickStop), kT, true);
  ASSERT_EQ(seq.phase(), StopPhase::kHolding);
  seq.emergencyStop(2 * kT);
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kQuickStop), 2 * kT, true), DriveRequest::kDisable);
  seq.step(all(hal::DriveStatus::kDisabled), 3 * kT, true);
  EXPECT_EQ(seq.phase(), StopPhase::kStopped);
  EXPECT_FALSE(seq.shutdownComplete());  // an e-stop is resettable, not a shutdown
}

TEST(StopSequence, AShutdownCannotBeRecovered) {
  StopSequence seq({0.1, 0.1});
  seq.shutdown(0.0);
  seq.step(all(hal::DriveStatus::kEnabled), 0.0, true);
  seq.step(all(hal::DriveStatus::kQuickStop), kT, true);
  seq.step(all(hal::DriveStatus::kDisabled), 2 * kT, true);
  seq.recover(3 * kT);
  EXPECT_EQ(seq.step(all(hal::DriveStatus::kDisabled), 3 * kT, true), DriveRequest::kNone);
  EXPECT_TRUE(seq.shutdownComplete());
}

}  // namespace
}  // namespace isc
