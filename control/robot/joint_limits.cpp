#include "control/robot/joint_limits.hpp"

#include <limits>

#include "control/math/simd.hpp"

namespace isc {

bool JointLimits::contains(const JointVector& q) const noexcept {
  return (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
}

bool JointLimits::containsSoft(const JointVector& q) const noexcept {
  return (q.array() >= (lower + margin).array()).all() && (q.array() <= (upper - margin).array()).all();
}

double JointLimits::minMargin(const JointVector& q) const noexcept {
  return (q - lower).cwiseMin(upper - q).minCoeff();
}

JointVector JointLimits::clampSoft(const JointVector& q) const noexcept {
  return q.cwiseMax(lower + margin).cwiseMin(upper - margin);
}

namespace {

constexpr double kTwoPi = 6.283185307179586476925;

/// The value congruent to x mod 2pi within [lo, hi] nearest ref, NaN when there is none;
/// for |x| < 3pi and limits inside ±3pi, where x + 2pi k, k = -2..2, are all such values.
/// T is double or simd::Double4.
template <typename T>
[[gnu::always_inline]] inline T nearestCongruent(T x, T ref, T lo, T hi) noexcept {
  T best = T{} + std::numeric_limits<double>::quiet_NaN();
  T bestDistance = T{} + std::numeric_limits<double>::infinity();
  for (const double shift : {0.0, -kTwoPi, kTwoPi, -2.0 * kTwoPi, 2.0 * kTwoPi}) {
    const T candidate = x + shift;
    const T distance = simd::absOf(candidate - ref);
    const auto better = (candidate >= lo) & (candidate <= hi) & (distance < bestDistance);
    best = better ? candidate : best;
    bestDistance = better ? distance : bestDistance;
  }
  return best;
}

/// The candidate x + 2pi k nearest ref (k = round((ref - x) / 2pi)) when it settles the
/// question alone — within [lo, hi], |k| <= 2 and nearer ref than 3 rad, so that every other
/// candidate is more than 2pi - 3 away — else NaN. Then it is what nearestCongruent picks, bit
/// for bit (the same x + shift with an exact shift): the usual case along a path, at a fifth
/// of the work.
[[gnu::always_inline]] inline simd::Double4 nearestCongruentFast(simd::Double4 x, simd::Double4 ref, simd::Double4 lo,
                                                                 simd::Double4 hi) noexcept {
  const simd::Double4 k = simd::roundToInteger((ref - x) * (1.0 / kTwoPi));
  const simd::Double4 candidate = x + k * kTwoPi;
  const auto settles = (candidate >= lo) & (candidate <= hi) & (simd::absOf(k) <= 2.0) &
                       (simd::absOf(candidate - ref) < 3.0);
  return settles ? candidate : simd::Double4{} + std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

bool JointLimits::wrapNearest(const JointVector& reference, JointVector& angle) const noexcept {
  JointVector best;
  using simd::Double4;
  // Joints 0-3 in one register, 4-5 in another padded with a lane that always fits.
  const auto inLanes = [&](auto rule) {
    const Double4 first = rule(Double4{angle[0], angle[1], angle[2], angle[3]},
                               Double4{reference[0], reference[1], reference[2], reference[3]},
                               Double4{lower[0], lower[1], lower[2], lower[3]}, Double4{upper[0], upper[1], upper[2], upper[3]});
    const Double4 second = rule(Double4{angle[4], angle[5], 0.0, 0.0}, Double4{reference[4], reference[5], 0.0, 0.0},
                                Double4{lower[4], lower[5], -1.0, -1.0}, Double4{upper[4], upper[5], 1.0, 1.0});
    best << first[0], first[1], first[2], first[3], second[0], second[1];
  };
  inLanes([](Double4 x, Double4 ref, Double4 lo, Double4 hi) { return nearestCongruentFast(x, ref, lo, hi); });
  if (!best.hasNaN()) {
    angle = best;
    return true;
  }
  inLanes([](Double4 x, Double4 ref, Double4 lo, Double4 hi) { return nearestCongruent(x, ref, lo, hi); });
  if (best.hasNaN()) return false;
  angle = best;
  return true;
}

}  // namespace isc
