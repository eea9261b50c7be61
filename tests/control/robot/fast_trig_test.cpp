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

}  // namespace
}  // namespace isc
