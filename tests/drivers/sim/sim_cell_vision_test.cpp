// The simulated cell's ideal tracker (drivers/sim/sim_cell): every capture arrives once, in
// order, its latency after it even when the latency is longer than a frame; the noise has the
// configured σ on each position and rotation-vector axis, from the seed alone; a latency the
// in-flight queue cannot hold is refused (docs/simulation.md).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "control/math/so3.hpp"
#include "drivers/sim/sim_cell.hpp"
#include "tests/support/test_data.hpp"

namespace isc::sim {
namespace {

SimCellParameters cameraParameters(double rate, double latency, double positionNoise = 0.0, double angleNoise = 0.0) {
  SimCellParameters p;
  p.visionPositionNoise = positionNoise;
  p.visionAngleNoise = angleNoise;
  p.gripperArm = test::viper850();
  p.cameraArm = test::viper850();
  p.visionRate = rate;
  p.visionLatency = latency;
  return p;
}

struct Arrival {
  double at;
  hal::VisionSample sample;
};

std::vector<Arrival> run(SimCell& cell, int ticks) {
  std::vector<Arrival> arrivals;
  for (int k = 0; k < ticks; ++k) {
    const hal::VisionReading r = cell.devices().vision.latest();
    if (r.status == hal::VisionReadStatus::kNewSample) arrivals.push_back({cell.time(), r.sample});
    cell.advance(SimFaults{});
  }
  return arrivals;
}

TEST(SimCellVision, GivenALatencyLongerThanAFrameWhenRunThenEveryCaptureArrivesOnceInOrderItsLatencyLater) {
  const RestingHand hand;
  SimCell cell(cameraParameters(25.0, 0.095), hand);  // 2.4 frames in flight
  const std::vector<Arrival> arrivals = run(cell, 2000);
  // Captures at 0, 40, ..., 1880 ms reach the reader by 1999 ms: those up to 1880 - 95.
  ASSERT_EQ(arrivals.size(), 48u);
  for (std::size_t i = 0; i < arrivals.size(); ++i) {
    EXPECT_EQ(arrivals[i].sample.sequence, i + 1) << i;
    EXPECT_NEAR(arrivals[i].sample.captureTime, 0.04 * static_cast<double>(i), 1e-9) << i;
    // Read at the first tick at or after capture + latency.
    EXPECT_GE(arrivals[i].at - arrivals[i].sample.captureTime, 0.095 - 1e-9) << i;
    EXPECT_LT(arrivals[i].at - arrivals[i].sample.captureTime, 0.095 + 1e-3 + 1e-9) << i;
  }
}

TEST(SimCellVision, GivenNoiseWhenManyFramesAreMeasuredThenEachAxisHasTheConfiguredSigmaAndTheSeedFixesThem) {
  const RestingHand hand;
  // A frame every tick.
  SimCell noisy(cameraParameters(1000.0, 0.0, 0.002, 0.0035), hand);
  SimCell again(cameraParameters(1000.0, 0.0, 0.002, 0.0035), hand);
  SimCell truth(cameraParameters(1000.0, 0.0), hand);
  const std::vector<Arrival> a = run(noisy, 20000), b = run(again, 20000), t = run(truth, 20000);
  ASSERT_EQ(a.size(), t.size());
  ASSERT_GT(a.size(), 19000u);
  double sumP[3] = {}, sumR[3] = {};
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].sample.cTo.p, b[i].sample.cTo.p) << i;  // the seed alone
    const Vec3 dp = a[i].sample.cTo.p - t[i].sample.cTo.p;
    const Vec3 dr = so3Log(Quat(a[i].sample.cTo.R * t[i].sample.cTo.R.transpose()));
    for (int j = 0; j < 3; ++j) {
      sumP[j] += dp[j] * dp[j];
      sumR[j] += dr[j] * dr[j];
    }
  }
  const auto n = static_cast<double>(a.size());
  // 20000 draws: the sample σ is within ~1 % (1/√(2n)) of the true one; 5 % is 7 standard errors.
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(std::sqrt(sumP[j] / n), 0.002, 0.05 * 0.002) << "position axis " << j;
    EXPECT_NEAR(std::sqrt(sumR[j] / n), 0.0035, 0.05 * 0.0035) << "rotation axis " << j;
  }
}

TEST(SimCellVision, GivenMoreFramesInFlightThanTheQueueHoldsWhenBuiltThenItIsRefused) {
  const RestingHand hand;
  EXPECT_THROW(SimCell(cameraParameters(100.0, 0.2), hand), std::invalid_argument);  // 20 frames
  EXPECT_NO_THROW(SimCell(cameraParameters(100.0, 0.14), hand));                     // 14
}

}  // namespace
}  // namespace isc::sim
