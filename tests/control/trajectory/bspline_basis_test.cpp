#include "control/trajectory/bspline_basis.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace isc {
namespace {

// Cox–de Boor recursion over all n+1 functions: an independent reference for A2.2/A2.3.
double coxDeBoor(const ClampedUniformKnots& U, int i, int p, double u) {
  if (p == 0) {
    const int span = U.findSpan(u);  // half-open spans, with u = 1 in the last one
    return i == span ? 1.0 : 0.0;
  }
  double value = 0.0;
  const double d1 = U.knot(i + p) - U.knot(i);
  const double d2 = U.knot(i + p + 1) - U.knot(i + 1);
  if (d1 > 0.0) value += (u - U.knot(i)) / d1 * coxDeBoor(U, i, p - 1, u);
  if (d2 > 0.0) value += (U.knot(i + p + 1) - u) / d2 * coxDeBoor(U, i + 1, p - 1, u);
  return value;
}

double basisOf(const SplineBasis& b, int i, const std::array<double, kActivePoints>& w) {
  const int k = i - b.firstIndex();
  return (k >= 0 && k < kActivePoints) ? w[static_cast<std::size_t>(k)] : 0.0;
}

TEST(SplineBasis, KnotVectorIsClampedAndUniform) {
  const ClampedUniformKnots U(7);  // n = 6: {0,0,0,0, 1/4, 2/4, 3/4, 1,1,1,1}
  const std::vector<double> expected{0, 0, 0, 0, 0.25, 0.5, 0.75, 1, 1, 1, 1};
  for (int i = 0; i < 11; ++i) EXPECT_EQ(U.knot(i), expected[static_cast<std::size_t>(i)]) << i;
}

TEST(SplineBasis, FindSpanCoversThreeToNAndSpecialCasesOne) {
  for (int count = kMinControlPoints; count <= kMaxControlPoints; ++count) {
    const ClampedUniformKnots U(count);
    const int n = count - 1;
    EXPECT_EQ(U.findSpan(0.0), 3);
    EXPECT_EQ(U.findSpan(1.0), n);
    EXPECT_EQ(U.findSpan(-0.5), 3);
    EXPECT_EQ(U.findSpan(1.5), n);
    for (int j = 3; j <= n; ++j) {
      EXPECT_EQ(U.findSpan(U.knot(j)), j) << count << " " << j;
      EXPECT_EQ(U.findSpan(std::nextafter(U.knot(j + 1), 0.0)), j) << count << " " << j;
    }
  }
}

TEST(SplineBasis, PartitionOfUnityNonNegativeAndLocal) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int count = kMinControlPoints; count <= kMaxControlPoints; ++count) {
    const ClampedUniformKnots U(count);
    for (int trial = 0; trial < 50; ++trial) {
      const double u = trial == 0 ? 0.0 : (trial == 1 ? 1.0 : unit(rng));
      const SplineBasis b = basisValues(U, u);
      double sum = 0.0;
      for (const double v : b.value) {
        EXPECT_GE(v, 0.0);
        sum += v;
      }
      EXPECT_NEAR(sum, 1.0, 1e-15);
      // Every B_i, i = 0..n, from the reference: zero outside j-3..j, equal inside.
      for (int i = 0; i < count; ++i) {
        EXPECT_NEAR(basisOf(b, i, b.value), coxDeBoor(U, i, 3, u), 1e-14) << count << " " << i << " " << u;
      }
    }
  }
}

TEST(SplineBasis, ClampedEndsSelectTheFirstAndLastControlPoint) {
  const ClampedUniformKnots U(9);
  const SplineBasis b0 = basisValues(U, 0.0);
  const SplineBasis b1 = basisValues(U, 1.0);
  EXPECT_EQ(b0.firstIndex(), 0);
  EXPECT_EQ(b0.value[0], 1.0);
  EXPECT_EQ(b1.firstIndex(), 5);
  EXPECT_EQ(b1.value[3], 1.0);
}

TEST(SplineBasis, DerivativesMatchValuesAndCentralDifferences) {
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double h = 1e-5;
  for (int count = kMinControlPoints; count <= kMaxControlPoints; ++count) {
    const ClampedUniformKnots U(count);
    for (int trial = 0; trial < 30; ++trial) {
      const double u = unit(rng);
      // Stay inside one span so the difference quotient sees one polynomial piece.
      const int j = U.findSpan(u);
      if (u - h <= U.knot(j) || u + h >= U.knot(j + 1)) continue;
      const SplineBasis d = basisDerivatives(U, u);
      const SplineBasis v = basisValues(U, u);
      const SplineBasis plus = basisValues(U, u + h);
      const SplineBasis minus = basisValues(U, u - h);
      double firstSum = 0.0;
      double secondSum = 0.0;
      for (std::size_t k = 0; k < kActivePoints; ++k) {
        EXPECT_NEAR(d.value[k], v.value[k], 1e-15);
        const double scale = static_cast<double>(count * count);
        EXPECT_NEAR(d.first[k], (plus.value[k] - minus.value[k]) / (2 * h), 1e-7 * scale);
        EXPECT_NEAR(d.second[k], (plus.value[k] - 2 * v.value[k] + minus.value[k]) / (h * h), 1e-3 * scale);
        firstSum += d.first[k];
        secondSum += d.second[k];
      }
      EXPECT_NEAR(firstSum, 0.0, 1e-11);
      EXPECT_NEAR(secondSum, 0.0, 1e-9);
    }
  }
}

TEST(SplineBasis, CumulativeBasisSumsFromTheRight) {
  const ClampedUniformKnots U(8);
  const SplineBasis b = basisDerivatives(U, 0.37);
  const SplineBasis c = cumulativeBasis(b);
  EXPECT_EQ(c.value[0], 1.0);
  EXPECT_NEAR(c.value[1], b.value[1] + b.value[2] + b.value[3], 1e-15);
  EXPECT_NEAR(c.value[2], b.value[2] + b.value[3], 1e-15);
  EXPECT_EQ(c.value[3], b.value[3]);
  EXPECT_NEAR(c.first[1], b.first[1] + b.first[2] + b.first[3], 1e-14);
  EXPECT_EQ(c.first[0], 0.0);
}

}  // namespace
}  // namespace isc
