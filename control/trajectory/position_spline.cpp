#include "control/trajectory/position_spline.hpp"

namespace isc {

PositionSpline::PositionSpline(int controlPointCount) noexcept : knots_(controlPointCount) {
  for (Vec3& x : x_) x.setZero();
}

bool PositionSpline::setControlPoints(std::span<const Vec3> points) noexcept {
  const auto count = static_cast<int>(points.size());
  if (count < kMinControlPoints || count > kMaxControlPoints) return false;
  knots_ = ClampedUniformKnots(count);
  for (std::size_t i = 0; i < points.size(); ++i) x_[i] = points[i];
  return true;
}

double PositionSpline::controlPointWeight(int i, double u) const noexcept {
  const SplineBasis b = basisValues(knots_, u);
  const int k = i - b.firstIndex();
  return (k >= 0 && k < kActivePoints) ? b.value[static_cast<std::size_t>(k)] : 0.0;
}

Vec3 PositionSpline::combine(int span, const std::array<double, kActivePoints>& w) const noexcept {
  const auto first = static_cast<std::size_t>(span - kSplineDegree);
  Vec3 sum = w[0] * x_[first];
  for (std::size_t k = 1; k < kActivePoints; ++k) sum += w[k] * x_[first + k];
  return sum;
}

}  // namespace isc
