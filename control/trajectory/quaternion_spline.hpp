#pragma once
// Orientation trajectory η(p, u), eq. (2): the cubic B-spline quaternion curve of Kim, Kim
// and Shin (SIGGRAPH 1995) in cumulative form, on the knots of γ. On span j,
//   η(u) = p_{j-3} · Π_{m=j-2..j} exp(ω_m B̃_m(u)),   ω_m = log(p_{m-1}⁻¹ p_m),
// with the full-angle exp/log of control/math/so3.hpp, so ω_m is the rotation vector (rad)
// from p_{m-1} to p_m expressed in the body frame of p_{m-1}. Quaternions rotate object-frame
// coordinates: R(η(u)) = oR_g(u) (see trajectory.hpp).
//
// Conventions of the derivatives (all WORLD = object frame F_O, the frame of the p_i):
// - angular velocity w.r.t. u: dR(η)/du = [ω_u]x R(η) (rad per unit u);
// - ∂η/∂δθ_i: a rotation δθ_i (rad) of control point i applied on the left, p_i ← exp(δθ_i) p_i,
//   moves the curve by η ← exp(δ) η with δ = (∂η/∂δθ_i) δθ_i + O(|δθ_i|²).
//   This matches the angular rows of a geometric Jacobian in the object frame.
// Closed form (as Sommer et al., CVPR 2020, specialised to degree 3 with left perturbations).
// With k = 1..3 counted within the span, q_k = p_{j-3+k}, ω_k = log(q_{k-1}⁻¹ q_k) and
// P_k = q_0 Π_{l<=k} exp(B̃_l ω_l) (so P_3 = η):
//   G_k = B̃_k R(P_{k-1}) Jl(B̃_k ω_k) Jl(ω_k)⁻¹ R(q_{k-1})ᵀ
//   ∂η/∂δθ_{j-3} = I - G_1,  ∂η/∂δθ_{j-3+k} = G_k - G_{k+1},  ∂η/∂δθ_j = G_3.
// They sum to I: rotating every p_i by δ rotates η by δ. Since Jl(B̃ω) Jl(ω)⁻¹ is itself a
// polynomial in [ω]x (scalars α, β) and P_0 = q_0,
//   G_k = C_k (B̃_k I + α_k [ω_k^w]x + β_k [ω_k^w]x²),  ω_k^w = R(q_{k-1}) ω_k,  C_k = R(P_{k-1} q_{k-1}⁻¹),
// and that is how a sample keeps them (OrientationSensitivity): the corrector only needs
// (∂η/∂δθ_i)ᵀ g for one g per sample, two cross products per factor, so the 3×3 blocks are
// never formed on its path.
//
// Consecutive control quaternions are kept in one hemisphere (p_{m-1}·p_m >= 0) by flipping
// signs on every set; ω_m does not depend on signs (log takes the w >= 0 representative), so this
// only keeps η's sign continuous across spans. Keep |ω_m| well below pi: at pi the log's branch
// cut makes the curve jump.
#include <array>
#include <span>

#include "control/math/types.hpp"
#include "control/trajectory/bspline_basis.hpp"

namespace isc {

/// ∂η/∂δθ_{j-3+k}, k = 0..3, at one u, in the factored form above (world frame).
struct OrientationSensitivity {
  std::array<Quat, kActivePoints> frame;         ///< C_k (index 0 unused, C_1 = identity)
  std::array<Vec3, kActivePoints> axis;          ///< ω_k^w (rad; index 0 unused)
  std::array<double, kActivePoints> weight{};    ///< B̃_k(u)
  std::array<double, kActivePoints> alpha{};     ///< α_k
  std::array<double, kActivePoints> beta{};      ///< β_k

  /// (∂η/∂δθ_{j-3+k})ᵀ g, k = 0..3: a gradient g w.r.t. the orientation (world frame)
  /// carried to the active control points.
  void transposeTimes(const Vec3& g, std::array<Vec3, kActivePoints>& out) const noexcept;
  /// The block ∂η/∂δθ_{j-3+k} itself, k in [0, 3] (tests, diagnostics).
  Mat3 block(int k) const noexcept;
};

class QuaternionSpline {
 public:
  /// All control quaternions identity; count = n + 1 in [kMinControlPoints, kMaxControlPoints].
  explicit QuaternionSpline(int controlPointCount = kMinControlPoints) noexcept;

  /// Replaces all control points (normalised, hemisphere-consistent); false (nothing changed)
  /// for a count out of range or a non-finite or zero quaternion.
  bool setControlPoints(std::span<const Quat> points) noexcept;
  /// Sets p_i (normalised, flipped into p_{i-1}'s hemisphere, followers re-flipped as needed)
  /// and refreshes ω_i, ω_{i+1}. False (nothing changed) for a non-finite or zero quaternion.
  bool setControlPoint(int i, const Quat& q) noexcept;
  const Quat& controlPoint(int i) const noexcept { return p_[static_cast<std::size_t>(i)]; }
  /// ω_m = log(p_{m-1}⁻¹ p_m) (rad, body frame of p_{m-1}), m in [1, n].
  const Vec3& relativeRotation(int m) const noexcept { return omega_[static_cast<std::size_t>(m)]; }
  int controlPointCount() const noexcept { return knots_.controlPointCount(); }
  const ClampedUniformKnots& knots() const noexcept { return knots_; }

  /// η(u), unit quaternion.
  Quat orientation(double u) const noexcept { return orientation(cumulativeBasis(basisValues(knots_, u))); }
  /// ω_u (rad per unit u, world frame): dR(η)/du = [ω_u]x R(η).
  Vec3 angularVelocity(double u) const noexcept {
    return angularVelocity(cumulativeBasis(basisDerivatives(knots_, u)));
  }

  /// The same from a cumulative basis (cumulativeBasis()) already evaluated at u; the angular
  /// velocity needs its first derivatives (from basisDerivatives()).
  Quat orientation(const SplineBasis& cumulative) const noexcept;
  Vec3 angularVelocity(const SplineBasis& cumulative) const noexcept;
  /// η(u) (unit), R(η(u)) = oR_g(u) and ∂η/∂δθ_{j-3+k}, k = 0..3 (world frame, see above):
  /// what the corrector needs at each sample.
  void evaluate(const SplineBasis& cumulative, Quat& q, Mat3& R, OrientationSensitivity& sensitivity) const noexcept;

 private:
  void refreshRelative(int m) noexcept;

  ClampedUniformKnots knots_;
  std::array<Quat, kMaxControlPoints> p_;
  std::array<Mat3, kMaxControlPoints> R_;  ///< R(p_i)
  // Per segment m = 1..n (index 0 unused), cached because a sample would otherwise spend three
  // logs and three inverse Jacobians on them: ω_m, R(p_{m-1}) ω_m, |ω_m|² and the [ω]x²
  // coefficient of Jl(ω_m)⁻¹.
  std::array<Vec3, kMaxControlPoints> omega_;
  std::array<Vec3, kMaxControlPoints> omegaWorld_;
  std::array<double, kMaxControlPoints> omegaSquaredNorm_{};
  std::array<double, kMaxControlPoints> inverseJacobianCoefficient_{};
};

}  // namespace isc
