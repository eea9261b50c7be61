#pragma once
// Position trajectory γ(x, u) = Σ_i x_i B_i(u), eq. (1): a clamped uniform cubic B-spline
// in R³ (m), expressed in the object frame F_O (see trajectory.hpp).
#include <array>
#include <span>

#include "control/math/types.hpp"
#include "control/trajectory/bspline_basis.hpp"

namespace isc {

class PositionSpline {
 public:
  /// All control points at the origin; controlPointCount = n + 1 in
  /// [kMinControlPoints, kMaxControlPoints] (checked by TrajectoryParameters::validate()).
  explicit PositionSpline(int controlPointCount = kMinControlPoints) noexcept;

  /// Replaces all control points; false (and nothing changed) unless
  /// kMinControlPoints <= points.size() <= kMaxControlPoints.
  bool setControlPoints(std::span<const Vec3> points) noexcept;
  /// x_i (m); i must be in [0, n].
  void setControlPoint(int i, const Vec3& x) noexcept { x_[static_cast<std::size_t>(i)] = x; }
  const Vec3& controlPoint(int i) const noexcept { return x_[static_cast<std::size_t>(i)]; }
  int controlPointCount() const noexcept { return knots_.controlPointCount(); }
  const ClampedUniformKnots& knots() const noexcept { return knots_; }

  /// γ(u) (m).
  Vec3 position(double u) const noexcept { return position(basisValues(knots_, u)); }
  /// dγ/du (m per unit u).
  Vec3 derivative(double u) const noexcept { return derivative(basisDerivatives(knots_, u)); }
  /// d²γ/du² (m per unit u²).
  Vec3 secondDerivative(double u) const noexcept { return secondDerivative(basisDerivatives(knots_, u)); }

  /// The same from a basis already evaluated at u (so γ and η share one evaluation).
  Vec3 position(const SplineBasis& b) const noexcept { return combine(b.span, b.value); }
  Vec3 derivative(const SplineBasis& b) const noexcept { return combine(b.span, b.first); }
  Vec3 secondDerivative(const SplineBasis& b) const noexcept { return combine(b.span, b.second); }

  /// ∂γ/∂x_i = B_i(u) I₃ (eq. (1) is linear in x): the scalar B_i(u); zero outside j-3..j.
  double controlPointWeight(int i, double u) const noexcept;

 private:
  Vec3 combine(int span, const std::array<double, kActivePoints>& w) const noexcept;

  ClampedUniformKnots knots_;
  std::array<Vec3, kMaxControlPoints> x_;
};

}  // namespace isc
