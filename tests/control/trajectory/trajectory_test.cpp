#include "control/trajectory/trajectory.hpp"

#include <gtest/gtest.h>

#include <random>

#include "control/trajectory/sampling.hpp"
#include "tests/support/random_trajectory.hpp"
#include "tests/support/alloc_counter.hpp"

namespace isc {
namespace {

TEST(Trajectory, SampleAgreesWithTheCurvesItIsMadeOf) {
  std::mt19937_64 rng(51);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Trajectory t = test::randomTrajectory(rng, 10);
  for (int trial = 0; trial < 200; ++trial) {
    const double u = trial == 0 ? 0.0 : (trial == 1 ? 1.0 : unit(rng));
    TrajectorySample s;
    t.sample(u, s);
    EXPECT_EQ(s.u, u);
    EXPECT_EQ(s.span, t.span(u));
    EXPECT_EQ(s.firstIndex, s.span - 3);
    EXPECT_LT((s.pose.p - t.position().position(u)).norm(), 1e-15);
    EXPECT_LT(test::rotationBetween(s.orientation, t.orientation().orientation(u)).norm(), 1e-15);
    EXPECT_TRUE(s.pose.R.isApprox(s.orientation.toRotationMatrix(), 1e-15));
    EXPECT_TRUE(s.pose.R.isApprox(t.pose(u).R, 1e-15));
    EXPECT_LT((s.pose.R.transpose() * s.pose.R - Mat3::Identity()).norm(), 1e-14);
    for (int k = 0; k < kActivePoints; ++k) {
      EXPECT_EQ(s.positionWeight[static_cast<std::size_t>(k)], t.position().controlPointWeight(s.firstIndex + k, u));
    }
  }
}

TEST(Trajectory, RejectsMismatchedOrInvalidControlPolygons) {
  std::mt19937_64 rng(52);
  const test::ControlPolygon c = test::randomPolygon(rng, 8);
  Trajectory t(8);
  ASSERT_TRUE(t.setControlPoints(c.positions(), c.orientations()));
  EXPECT_FALSE(t.setControlPoints(c.positions().first(7), c.orientations()));
  std::array<Quat, 8> bad;
  std::copy(c.p.begin(), c.p.begin() + 8, bad.begin());
  bad[5].coeffs().setZero();
  EXPECT_FALSE(t.setControlPoints(c.positions(), bad));
  EXPECT_EQ(t.controlPointCount(), 8);
  EXPECT_LT(test::rotationBetween(t.orientation().controlPoint(5), c.p[5]).norm(), 1e-15);
}

TEST(Trajectory, SampleNeverAllocates) {
  std::mt19937_64 rng(53);
  const Trajectory t = test::randomTrajectory(rng, 16);
  SampleGrid grid;
  std::array<TrajectorySample, kMaxSamples> samples;
  test::NoAllocGuard guard;
  ASSERT_TRUE(uniformSamples(0.3, kMaxSamples, grid));
  for (int s = 0; s < grid.count; ++s) {
    t.sample(grid.u[static_cast<std::size_t>(s)], samples[static_cast<std::size_t>(s)]);
  }
  EXPECT_EQ(guard.allocations(), 0u);
  EXPECT_TRUE(samples[kMaxSamples - 1].pose.p.allFinite());
}

TEST(TrajectorySampling, WeightsIntegrateTheRemainingInterval) {
  std::mt19937_64 rng(54);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double uNow = trial == 0 ? 0.0 : (trial == 1 ? 1.0 : unit(rng));
    const int S = std::uniform_int_distribution<int>(2, kMaxSamples)(rng);
    SampleGrid g;
    ASSERT_TRUE(uniformSamples(uNow, S, g));
    ASSERT_EQ(g.count, S);
    double sum = 0.0;
    double linear = 0.0;  // trapezoid is exact for u
    for (std::size_t s = 0; s < static_cast<std::size_t>(S); ++s) {
      sum += g.weight[s];
      linear += g.weight[s] * g.u[s];
      if (s > 0) {
        EXPECT_GE(g.u[s], g.u[s - 1]);
      }
    }
    EXPECT_EQ(g.u[0], uNow);
    EXPECT_EQ(g.u[static_cast<std::size_t>(S - 1)], 1.0);
    EXPECT_NEAR(sum, 1.0 - uNow, 1e-14);
    EXPECT_NEAR(linear, 0.5 * (1.0 - uNow * uNow), 1e-14);
  }
}

TEST(TrajectorySampling, AnchoredSamplesStayOnAFixedGridAndIntegrateTheRemainder) {
  std::mt19937_64 rng(55);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double uNow = trial == 0 ? 0.0 : (trial == 1 ? 1.0 : unit(rng));
    const int S = std::uniform_int_distribution<int>(2, kMaxSamples)(rng);
    SampleGrid g;
    ASSERT_TRUE(anchoredSamples(uNow, S, g));
    ASSERT_GE(g.count, 2);
    ASSERT_LE(g.count, S);
    double sum = 0.0, linear = 0.0;
    const double h = 1.0 / (S - 1);
    for (std::size_t s = 0; s < static_cast<std::size_t>(g.count); ++s) {
      sum += g.weight[s];
      linear += g.weight[s] * g.u[s];
      if (s > 0) {
        EXPECT_TRUE(g.u[s] > g.u[s - 1] || uNow == 1.0);
        // Every sample after the first is a point of the fixed grid.
        EXPECT_NEAR(std::remainder(g.u[s], h), 0.0, 1e-12);
      }
    }
    EXPECT_EQ(g.u[0], uNow);
    EXPECT_EQ(g.u[static_cast<std::size_t>(g.count - 1)], 1.0);
    EXPECT_NEAR(sum, 1.0 - uNow, 1e-14);
    EXPECT_NEAR(linear, 0.5 * (1.0 - uNow * uNow), 1e-14);
  }
  // Moving u_now a little does not move the samples beyond it.
  SampleGrid a, b;
  anchoredSamples(0.30, 64, a);
  anchoredSamples(0.301, 64, b);
  EXPECT_EQ(a.u[5], b.u[5]);
}

// The corrector tabulates the basis at the grid points of anchoredSamples(0, S): that is only
// right if every later grid names, by gridIndex, a point that is the same double.
TEST(TrajectorySampling, AnchoredGridIndexNamesTheSameDoubleForEveryUNow) {
  std::mt19937_64 rng(56);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int S = std::uniform_int_distribution<int>(2, kMaxSamples)(rng);
    SampleGrid all;
    ASSERT_TRUE(anchoredSamples(0.0, S, all));
    ASSERT_EQ(all.count, S);
    for (int k = 0; k < S; ++k) EXPECT_EQ(all.gridIndex[static_cast<std::size_t>(k)], k);
    const double uNow = trial < 3 ? 0.5 * trial : unit(rng);
    SampleGrid g;
    ASSERT_TRUE(anchoredSamples(uNow, S, g));
    for (std::size_t s = 0; s < static_cast<std::size_t>(g.count); ++s) {
      const int k = g.gridIndex[s];
      if (k < 0) {
        EXPECT_EQ(s, 0u);
        continue;
      }
      ASSERT_LT(k, S);
      EXPECT_EQ(g.u[s], all.u[static_cast<std::size_t>(k)]) << "S=" << S << " s=" << s;
    }
  }
}

TEST(Trajectory, SampleWithAGivenBasisIsTheSampleBitForBit) {
  std::mt19937_64 rng(57);
  const Trajectory t = test::randomTrajectory(rng, 9);
  for (const double u : {0.0, 0.123, 0.5, 0.999, 1.0}) {
    TrajectorySample a;
    TrajectorySample b;
    t.sample(u, a);
    t.sample(u, basisValues(t.position().knots(), u), b);
    EXPECT_EQ(a.pose.p, b.pose.p);
    EXPECT_EQ(a.pose.R, b.pose.R);
    EXPECT_EQ(a.orientation.coeffs(), b.orientation.coeffs());
    EXPECT_EQ(a.positionWeight, b.positionWeight);
    EXPECT_EQ(a.firstIndex, b.firstIndex);
  }
}

TEST(TrajectorySampling, RejectsSampleCountsOutsideTheCapacity) {
  SampleGrid g;
  EXPECT_FALSE(uniformSamples(0.0, 1, g));
  EXPECT_EQ(g.count, 0);
  EXPECT_FALSE(uniformSamples(0.0, kMaxSamples + 1, g));
  EXPECT_TRUE(uniformSamples(-0.2, 3, g));
  EXPECT_EQ(g.u[0], 0.0);
}

}  // namespace
}  // namespace isc
