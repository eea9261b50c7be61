// The firmware's tick against the simulated cell, GIVEN / WHEN / THEN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "control/robot/viper_kinematics.hpp"
#include "firmware/loop/firmware_loop.hpp"
#include "drivers/sim/scripted_hand.hpp"
#include "firmware/simulated_loop.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

/// The closed loop, lock-step, under a scripted hand; every tick's record kept.
struct CellRun {
  SystemConfig config = defaultSystemConfig();
  std::vector<sim::HandWindow> hand;  // fractions of the device's travel (docs/simulation.md)
  SimulatedLoop::WrapDevices wrapDevices;
  std::unique_ptr<sim::ScriptedHand> script;
  std::unique_ptr<SimulatedLoop> sim;
  sim::SimFaults faults;
  std::vector<TelemetryRecord> records;

  void build() {
    script = std::make_unique<sim::ScriptedHand>(hand, config.sim.deviceTravel);
    sim = std::make_unique<SimulatedLoop>(config, *script, 0, nullptr, wrapDevices);
    sim->start();
  }
  FirmwareLoop& loop() { return sim->loop(); }
  sim::SimCell& cell() { return sim->cell(); }
  void runFor(double seconds) {
    const auto ticks = static_cast<long>(std::lround(seconds / config.controller.period));
    for (long k = 0; k < ticks; ++k) {
      sim->tick(faults);
      records.push_back(sim->loop().lastRecord());
    }
  }
};

TEST(ClosedLoop, GivenAnIdleOperatorAndAnIdealTrackerWhenTheCellRunsThenNothingMovesAndNoFaultIsRaised) {
  CellRun run;
  run.config.sim.visionPositionNoise = 0.0;
  run.config.sim.visionAngleNoise = 0.0;
  run.build();
  run.runFor(3.0);
  EXPECT_EQ(run.loop().controller().phase(), ControllerPhase::kRunning);
  const TelemetryRecord& last = run.records.back();
  EXPECT_EQ(last.fault, 0) << "fault " << last.fault;
  EXPECT_NEAR(last.u, 0.0, 1e-12);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(last.qcmd[static_cast<std::size_t>(i)], run.config.sim.gripperQ0[i], 2e-3);
  EXPECT_LT(last.vision_age_ms, 100.0);
  EXPECT_GE(last.vision_age_ms, 0.0);
}

// With the default tracker's noise (σ 2 mm and 3.5 mrad per axis and body, 25 Hz) the
// commanded pose follows the filtered object estimate, so an idle gripper moves a little.
// How little it must: within the tolerance the experiments hold the final pose to (5 mm,
// 2°). Measured: 2.1 mm and 3.5 mrad (with a one-stage filter, whose velocity steps at
// every frame, the joint command overshot to 3.4 mm and 10.3 mrad; docs/corrector.md).
TEST(ClosedLoop, GivenAnIdleOperatorAndANoisyTrackerWhenTheCellRunsThenTheGripperHoldsWithinTheFilteredNoise) {
  CellRun run;
  ASSERT_GT(run.config.sim.visionPositionNoise, 0.0) << "the default tracker is noisy";
  run.build();
  run.runFor(3.0);
  const TelemetryRecord& last = run.records.back();
  EXPECT_EQ(last.fault, 0) << "fault " << last.fault;
  EXPECT_NEAR(last.u, 0.0, 1e-12);
  const ViperModel& arm = *run.config.controller.gripperArm;
  const Pose start = flangePose(arm, run.config.sim.gripperQ0);
  double worstP = 0.0, worstR = 0.0;
  for (std::size_t k = 500; k < run.records.size(); ++k) {  // after the first estimate settles
    JointVector q;
    for (int i = 0; i < 6; ++i) q[i] = run.records[k].qcmd[static_cast<std::size_t>(i)];
    const Pose p = flangePose(arm, q);
    worstP = std::max(worstP, (p.p - start.p).norm());
    worstR = std::max(worstR, Eigen::AngleAxisd(start.R.transpose() * p.R).angle());
  }
  EXPECT_LT(worstP, 5e-3);
  EXPECT_LT(worstR, 2.0 * M_PI / 180.0);
  RecordProperty("worst_position_m", std::to_string(worstP));
  RecordProperty("worst_angle_rad", std::to_string(worstR));
  std::printf("idle with the default tracker's noise: the command within %.2f mm and %.2f mrad of q0's pose\n",
              worstP * 1e3, worstR * 1e3);
}

// The first estimate is the mean of settle_frames frames: until the last of them arrives the
// arms are held, no trajectory exists and no force is rendered.
TEST(ClosedLoop, GivenTheFirstFramesWhenTheyArriveThenTheTrajectoryIsPlannedOnlyAfterSettleFrames) {
  CellRun run;
  const SimConfig& camera = run.config.sim;
  const int settle = run.config.controller.estimator.settleFrames;
  ASSERT_GT(settle, 1);
  run.build();
  double firstRunning = -1.0;
  for (int k = 0; k < 1000 && firstRunning < 0.0; ++k) {
    run.sim->tick(run.faults);
    if (run.loop().controller().phase() == ControllerPhase::kRunning) {
      firstRunning = run.loop().lastRecord().t;
    } else {
      for (const double f : run.loop().lastRecord().tau) EXPECT_EQ(f, 0.0) << "a force before the plan, tick " << k;
    }
  }
  // The settle-th capture is at (settle - 1) / rate; it is read the tick after its latency.
  const double ready = (settle - 1) / camera.visionRate + camera.visionLatency;
  EXPECT_GE(firstRunning, ready - 1e-9);
  EXPECT_LE(firstRunning, ready + 2e-3 + 1e-9);
}

TEST(ClosedLoop, GivenTheOperatorPushesForwardWhenItRunsThenTheGripperReachesThePreGraspPose) {
  CellRun run;
  run.hand.push_back({.from = 1.0, .to = 1e9, .lambdaU = 1.0});
  run.build();
  run.runFor(25.0);
  const TelemetryRecord& last = run.records.back();
  ASSERT_NEAR(last.u, 1.0, 1e-9) << "fault " << last.fault;
  const Pose g = run.cell().gripperPose();
  const Pose& o = run.cell().objectPose();
  const Vec3 toObject = o.p - g.p;
  EXPECT_NEAR(toObject.norm(), run.config.controller.trajectory.approachDistance, 5e-3);
  EXPECT_LT(std::acos(std::clamp(g.R.col(2).dot(toObject.normalized()), -1.0, 1.0)), 2.0 * M_PI / 180.0);
  // The command never jumped: per-tick joint change within the velocity limit.
  const JointVector vmax = run.config.controller.gripperCommand.maxVelocity * run.config.controller.period;
  for (std::size_t k = 1; k < run.records.size(); ++k) {
    for (std::size_t j = 0; j < 6; ++j) {
      ASSERT_LE(std::fabs(run.records[k].qcmd[j] - run.records[k - 1].qcmd[j]), vmax[static_cast<int>(j)] * (1 + 1e-6))
          << "tick " << k << " joint " << j;
    }
  }
}

TEST(ClosedLoop, GivenVisionDropsOutThenEditsFreezeThenTheArmsStop) {
  CellRun run;
  run.build();
  run.runFor(2.0);
  run.faults.visionDropout = true;
  run.runFor(0.2);
  EXPECT_EQ(run.records.back().fault, static_cast<int>(FaultCode::kVisionStale));
  run.runFor(0.5);
  EXPECT_EQ(run.records.back().fault, static_cast<int>(FaultCode::kVisionLost));
  EXPECT_EQ(run.loop().safety().state(), SafetyState::kSafeStop);
}

TEST(ClosedLoop, GivenTheHapticLinkIsLostThenTheForceIsZeroAndTheSlaveHolds) {
  CellRun run;
  run.hand.push_back({.from = 0.5, .to = 100.0, .lambda = Vec3(0.0, 0.5, 0.0)});
  run.build();
  run.runFor(2.0);
  run.faults.hapticLinkLoss = true;
  run.runFor(0.01);
  const TelemetryRecord held = run.records.back();
  run.runFor(0.05);  // a short loss: the slave holds its command, nothing latches
  const TelemetryRecord& shortLoss = run.records.back();
  EXPECT_EQ(shortLoss.fault, static_cast<int>(FaultCode::kHapticLinkLost));
  for (const double t : shortLoss.tau) EXPECT_EQ(t, 0.0);
  for (std::size_t j = 0; j < 6; ++j) EXPECT_EQ(shortLoss.qcmd[j], held.qcmd[j]);
  EXPECT_EQ(run.loop().safety().state(), SafetyState::kNormal);
  run.runFor(0.5);  // longer than haptic_loss_stop_ms: an e-stop could have gone unseen, so it latches
  EXPECT_EQ(run.loop().safety().state(), SafetyState::kSafeStop);
  EXPECT_EQ(run.loop().safety().latchedCause(), FaultCode::kHapticLinkLost);
  for (const double t : run.records.back().tau) EXPECT_EQ(t, 0.0);
}

TEST(ClosedLoop, GivenADriveFaultThenEveryDriveQuickStops) {
  CellRun run;
  run.build();
  run.runFor(2.0);
  run.faults.driveFault = true;
  run.runFor(0.01);
  EXPECT_EQ(run.loop().safety().state(), SafetyState::kSafeStop);
  EXPECT_EQ(run.records.back().fault, static_cast<int>(FaultCode::kDriveFault));
  const hal::JointDriveState camera = run.cell().devices().cameraArm.read();
  for (const hal::DriveStatus s : camera.status) EXPECT_EQ(s, hal::DriveStatus::kQuickStop);
}

/// A haptic device that reports NaN positions: they must never reach an output.
struct PoisonedHaptic : hal::HapticDevice {
  hal::HapticDevice& inner;
  bool poison = false;
  explicit PoisonedHaptic(hal::HapticDevice& d) : inner(d) {}
  hal::HapticState read() noexcept override {
    hal::HapticState s = inner.read();
    if (poison) s.position[1] = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  hal::HapticWriteResult write(const hal::HapticCommand& c) noexcept override { return inner.write(c); }
};

TEST(ClosedLoop, GivenNonFiniteInputsThenNoNanReachesAWriteAndTheFaultIsFlagged) {
  CellRun run;
  std::unique_ptr<PoisonedHaptic> poisoned;
  run.wrapDevices = [&poisoned](const Devices& d) {
    poisoned = std::make_unique<PoisonedHaptic>(d.haptic);
    return Devices{*poisoned, d.gripperArm, d.cameraArm, d.vision, d.clock};
  };
  run.build();
  run.runFor(1.0);
  poisoned->poison = true;
  run.runFor(0.5);
  const TelemetryRecord& last = run.records.back();
  EXPECT_EQ(last.fault, static_cast<int>(FaultCode::kNonFiniteInput));
  for (const TelemetryRecord& r : run.records) {
    for (const double v : r.qcmd) ASSERT_TRUE(std::isfinite(v));
    for (const double v : r.tau) ASSERT_TRUE(std::isfinite(v));
  }
}

TEST(ClosedLoop, TheTickDoesNotAllocate) {
  CellRun run;
  run.build();
  run.runFor(1.0);
  test::NoAllocGuard guard;
  for (int k = 0; k < 200; ++k) run.sim->tick(run.faults);
  EXPECT_EQ(guard.allocations(), 0u);
}

}  // namespace
}  // namespace isc
