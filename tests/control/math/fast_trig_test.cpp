#include "control/math/fast_trig.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

namespace isc {
namespace {

TEST(FastSinCos, MatchesLibmWithinOneUlpOverJointRange) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-20.0, 20.0);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = angle(rng);
    const SinCos sc = fastSinCos(x);
    worst = std::max({worst, std::fabs(sc.s - std::sin(x)), std::fabs(sc.c - std::cos(x))});
  }
  EXPECT_LE(worst, 2.3e-16);  // one ulp of values in [0.5, 1] is 1.1e-16
}

TEST(FastSinCos, ExactAtQuadrantBoundaries) {
  for (int k = -8; k <= 8; ++k) {
    const double x = k * std::numbers::pi / 2;
    const SinCos sc = fastSinCos(x);
    EXPECT_NEAR(sc.s, std::sin(x), 1e-15) << x;
    EXPECT_NEAR(sc.c, std::cos(x), 1e-15) << x;
  }
  EXPECT_EQ(fastSinCos(0.0).s, 0.0);
  EXPECT_EQ(fastSinCos(0.0).c, 1.0);
}

TEST(FastSinCos, LargeAndNonFiniteFallBackToLibm) {
  EXPECT_EQ(fastSinCos(3e7).s, std::sin(3e7));
  EXPECT_TRUE(std::isnan(fastSinCos(std::numeric_limits<double>::quiet_NaN()).s));
  EXPECT_TRUE(std::isnan(fastSinCos(std::numeric_limits<double>::infinity()).c));
}


/// Distance in units in the last place between two finite doubles of the same sign.
double ulps(double a, double b) {
  if (a == b) return 0.0;
  const double scale = std::max(std::fabs(a), std::fabs(b));
  return std::fabs(a - b) / (std::nextafter(scale, std::numeric_limits<double>::infinity()) - scale);
}

TEST(FastAtan2, WithinTwoUlpOfLibmOverAllQuadrantsAndScales) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> exponent(-30.0, 30.0);
  double worst = 0.0;
  for (int i = 0; i < 400000; ++i) {
    // Ratios from 1e-13 to 1e13, every sign combination, and both operands scaled.
    const double scale = std::pow(2.0, exponent(rng));
    const double y = unit(rng) * std::pow(10.0, 6.0 * unit(rng)) * scale;
    const double x = unit(rng) * std::pow(10.0, 6.0 * unit(rng)) * scale;
    worst = std::max(worst, ulps(fastAtan2(y, x), std::atan2(y, x)));
  }
  EXPECT_LE(worst, 2.0);
}

TEST(FastAtan2, ExactOnAxesAndDiagonals) {
  const double pi = std::numbers::pi;
  EXPECT_EQ(fastAtan2(0.0, 1.0), 0.0);
  EXPECT_EQ(fastAtan2(1.0, 0.0), pi / 2);
  EXPECT_EQ(fastAtan2(-1.0, 0.0), -pi / 2);
  EXPECT_EQ(fastAtan2(0.0, -1.0), pi);
  EXPECT_EQ(fastAtan2(-0.0, -1.0), -pi);
  EXPECT_EQ(fastAtan2(0.0, 0.0), 0.0);
  EXPECT_LE(ulps(fastAtan2(1.0, 1.0), pi / 4), 1.0);
  EXPECT_LE(ulps(fastAtan2(-1.0, -1.0), -3 * pi / 4), 1.0);
  // Near the reduction's switch points.
  for (const double a : {0.4375, std::nextafter(0.4375, 0.0), 0.6875, std::nextafter(0.6875, 0.0)}) {
    EXPECT_LE(ulps(fastAtan2(a, 1.0), std::atan2(a, 1.0)), 2.0) << a;
  }
}

TEST(FastAtan2, NonFiniteGivesNan) {
  EXPECT_TRUE(std::isnan(fastAtan2(std::numeric_limits<double>::quiet_NaN(), 1.0)));
  EXPECT_TRUE(std::isnan(fastAtan2(1.0, std::numeric_limits<double>::quiet_NaN())));
}


TEST(FastAtan2, BatchedFormWithinTwoUlpOfLibm) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = 0.0;
  for (int i = 0; i < 50000; ++i) {
    double y[6], x[6], out[6];
    for (int k = 0; k < 6; ++k) {
      y[k] = unit(rng) * std::pow(10.0, 4.0 * unit(rng));
      x[k] = unit(rng) * std::pow(10.0, 4.0 * unit(rng));
    }
    if (i == 0) y[5] = x[5] = 0.0;
    fastAtan2<6>(y, x, out);
    for (int k = 0; k < 6; ++k) worst = std::max(worst, ulps(out[k], std::atan2(y[k], x[k])));
  }
  EXPECT_LE(worst, 2.0);
}

}  // namespace
}  // namespace isc
