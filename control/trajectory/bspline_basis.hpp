#pragma once
// Knot vector and basis functions B_i(u) shared by γ (eq. 1) and η (eq. 2).
// Piegl & Tiller, The NURBS Book, A2.1 (FindSpan), A2.2 (BasisFuns), A2.3 (DersBasisFuns),
// specialised to degree 3 so every loop has a compile-time bound.
#include <array>

#include "control/trajectory/trajectory_capacities.hpp"

namespace isc {

/// Clamped uniform cubic knot vector U = {0,0,0,0, 1/(n-2), …, (n-3)/(n-2), 1,1,1,1} for n+1
/// control points (n + 5 knots u_0 … u_{n+4}). There are n-2 non-empty spans [u_j, u_{j+1}),
/// j = 3..n. Knots and the basis' per-span reciprocals are tabulated once: computed per call, their
/// divisions were a fifth of Trajectory::sample.
class ClampedUniformKnots {
 public:
  /// controlPointCount = n + 1, in [kMinControlPoints, kMaxControlPoints]; TrajectoryParameters::
  /// validate() rejects other counts at start-up, and here they are clamped into the range so that
  /// no index can leave the tables.
  explicit ClampedUniformKnots(int controlPointCount) noexcept;

  int controlPointCount() const noexcept { return n_ + 1; }
  /// n, the index of the last control point.
  int lastIndex() const noexcept { return n_; }
  /// u_i (dimensionless), i in [0, n+4] (clamped into it).
  double knot(int i) const noexcept;
  /// Span j in [3, n] with u_j <= u < u_{j+1}; u >= 1 gives the last non-empty span n and
  /// u <= 0 the first, 3 (A2.1's special case of u = u_{n+1}). Constant time: the knots are
  /// uniform, so the span is floor(u (n-2)) + 3, corrected once against the stored rounding.
  int findSpan(double u) const noexcept;

  /// 1 / (u_{j+r+1} - u_{j+1-d+r}) for d = 1..3, r = 0..d-1 (A2.2's denominators, which do not
  /// depend on u), flattened as index d(d-1)/2 + r: basisValues() then needs no division.
  static constexpr std::size_t kReciprocalsPerSpan = kSplineDegree * (kSplineDegree + 1) / 2;
  using SpanReciprocals = std::array<double, kReciprocalsPerSpan>;
  const SpanReciprocals& reciprocals(int span) const noexcept { return reciprocals_[static_cast<std::size_t>(span)]; }

 private:
  int n_;
  std::array<double, kMaxControlPoints + kSplineDegree + 1> u_{};
  std::array<SpanReciprocals, kMaxControlPoints> reciprocals_{};
};

/// The kActivePoints basis functions that are non-zero on span j, B_{j-3+k}(u), k = 0..3,
/// and their derivatives w.r.t. u. Unused derivative arrays stay zero.
struct SplineBasis {
  int span = kSplineDegree;                    ///< j
  std::array<double, kActivePoints> value{};   ///< B_{j-3+k}(u)
  std::array<double, kActivePoints> first{};   ///< dB_{j-3+k}/du
  std::array<double, kActivePoints> second{};  ///< d²B_{j-3+k}/du²

  int firstIndex() const noexcept { return span - kSplineDegree; }
};

/// Values only (A2.2); u is clamped to [0, 1].
SplineBasis basisValues(const ClampedUniformKnots& knots, double u) noexcept;
/// Values, first and second derivatives (A2.3); u is clamped to [0, 1]. At u = 1 the
/// derivatives are the left limits (span n).
SplineBasis basisDerivatives(const ClampedUniformKnots& knots, double u) noexcept;

/// Cumulative basis of Kim–Kim–Shin, eq. (2): B̃_m(u) = Σ_{l>=m} B_l(u). On span j, B̃_m = 1 for
/// m <= j-3 and 0 for m > j, so only B̃_{j-2}, B̃_{j-1}, B̃_j (index k = 1..3) vary; index 0
/// is B̃_{j-3} = 1 (derivatives 0).
SplineBasis cumulativeBasis(const SplineBasis& basis) noexcept;

}  // namespace isc
