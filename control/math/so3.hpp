#pragma once
// Exponential and logarithm of unit quaternions, and the SO(3) Jacobians that the
// trajectory derivatives need (paper, eq. (2), (5) and Appendix A/B).
//
// Convention, used everywhere in isc: FULL-ANGLE rotation vectors. exp(v) is the
// unit quaternion of a rotation by |v| (rad) about v/|v|, i.e. [cos(|v|/2), sin(|v|/2) v/|v|];
// log is its inverse on the w >= 0 representative, so |log(q)| is in [0, pi]. The paper's
// half-angle exp(½ ω dt) of eq. (5) is therefore written so3Exp(ω dt) here.
//
// Jacobians (Sola et al., "A micro Lie theory", 2018, eq. (143)-(146)):
//   exp(v + d) ≈ exp(Jl(v) d) exp(v)   (left Jacobian, world-frame increment)
//   exp(v + d) ≈ exp(v) exp(Jr(v) d)   (right Jacobian, body-frame increment)
// with Jr(v) = Jl(-v) = Jl(v)^T.
#include <cmath>
#include <numbers>

#include "control/math/fast_trig.hpp"
#include "control/math/types.hpp"

namespace isc {

namespace so3detail {

// Below these angles (rad) the closed forms lose more than ~1e-12 relative to
// cancellation and the truncated series (next term < 1e-16) take over.
inline constexpr double kSeriesAngle = 0.1;
// Below this angle (rad) the longer polynomials of so3ExpAndLeftJacobianCoefficientsSmall
// are exact to rounding (first omitted terms < 1e-18 relative at θ = 1).
inline constexpr double kPolynomialAngle = 1.0;

/// sin(x)/x for x >= 0, given s = sin(x); exact enough at x -> 0 with the series.
inline double sinc(double x, double s) noexcept {
  if (x < 1e-4) {
    const double x2 = x * x;
    return 1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0));
  }
  return s / x;
}

/// (x - sin x)/x^3 (the [v]x^2 coefficient of Jl), x = |v| rad.
inline double cubicCoefficient(double x, double s) noexcept {
  if (x < kSeriesAngle) {
    const double x2 = x * x;
    return 1.0 / 6.0 - x2 * (1.0 / 120.0 - x2 * (1.0 / 5040.0 - x2 * (1.0 / 362880.0)));
  }
  return (x - s) / (x * x * x);
}

/// I + a [v]x + b [v]x^2 written out element by element ([v]x^2 = v vᵀ - |v|² I): built from
/// Eigen expressions, this spilled to the stack in the sample loop and cost a third of its time.
inline Mat3 identityPlusSkewTerms(const Vec3& v, double a, double b) noexcept {
  const double x = v.x();
  const double y = v.y();
  const double z = v.z();
  const double bxy = b * x * y;
  const double bxz = b * x * z;
  const double byz = b * y * z;
  const double bxx = b * x * x;
  const double byy = b * y * y;
  const double bzz = b * z * z;
  Mat3 M;
  M << 1.0 - byy - bzz, bxy - a * z, bxz + a * y,  //
      bxy + a * z, 1.0 - bxx - bzz, byz - a * x,   //
      bxz - a * y, byz + a * x, 1.0 - bxx - byy;
  return M;
}

}  // namespace so3detail

/// exp: R^3 -> S^3, full-angle rotation vector v (rad) to unit quaternion.
inline Quat so3Exp(const Vec3& v) noexcept {
  const double theta = v.norm();
  const SinCos h = fastSinCos(0.5 * theta);
  // sin(θ/2)/θ = ½ sinc(θ/2)
  const double k = 0.5 * so3detail::sinc(0.5 * theta, h.s);
  return Quat(h.c, k * v.x(), k * v.y(), k * v.z());
}

/// log: S^3 -> R^3, the rotation vector (rad, norm in [0, pi]) of unit quaternion q.
/// q and -q give the same result (the w >= 0 representative is used). atan2 keeps full
/// accuracy near pi, where acos(w) would lose half the digits.
inline Vec3 so3Log(const Quat& q) noexcept {
  const double sign = q.w() < 0.0 ? -1.0 : 1.0;
  const double w = sign * q.w();
  const Vec3 u = sign * q.vec();
  const double s = u.norm();
  if (s < 1e-6) {
    // 2 atan(s/w)/s = (2/w)(1 - (s/w)^2/3 + ...), w ≈ 1 here.
    const double r = s / w;
    return (2.0 / w) * (1.0 - r * r * (1.0 / 3.0)) * u;
  }
  return (2.0 * std::atan2(s, w) / s) * u;
}

/// Left Jacobian Jl(v) of SO(3): exp(v + d) ≈ exp(Jl(v) d) exp(v).
inline Mat3 so3LeftJacobian(const Vec3& v) noexcept {
  const double theta = v.norm();
  const SinCos h = fastSinCos(0.5 * theta);
  const double sincHalf = so3detail::sinc(0.5 * theta, h.s);
  // (1 - cos θ)/θ^2 = ½ sinc(θ/2)^2: no cancellation at small θ.
  const double a = 0.5 * sincHalf * sincHalf;
  const double b = so3detail::cubicCoefficient(theta, 2.0 * h.s * h.c);
  return so3detail::identityPlusSkewTerms(v, a, b);
}

/// Right Jacobian Jr(v) = Jl(-v) = Jl(v)^T: exp(v + d) ≈ exp(v) exp(Jr(v) d).
inline Mat3 so3RightJacobian(const Vec3& v) noexcept {
  return so3LeftJacobian(-v);
}

/// Jl(v)⁻¹ = I - ½ [v]x + b [v]x²: the coefficient b for θ = |v| (rad), θ <= pi.
inline double so3LeftJacobianInverseCoefficient(double theta) noexcept {
  if (theta < so3detail::kSeriesAngle) {
    const double t2 = theta * theta;
    return 1.0 / 12.0 + t2 * (1.0 / 720.0 + t2 * (1.0 / 30240.0 + t2 * (1.0 / 1209600.0)));
  }
  // (1 - (θ/2) cot(θ/2)) / θ^2; cot(θ/2) is finite for θ <= pi, where log lands.
  const SinCos h = fastSinCos(0.5 * theta);
  return (1.0 - 0.5 * theta * h.c / h.s) / (theta * theta);
}

/// Jl(v)^{-1}: d log(exp(e) exp(v))/de at e = 0. Valid for |v| < 2 pi (finite at pi).
inline Mat3 so3LeftJacobianInverse(const Vec3& v) noexcept {
  return so3detail::identityPlusSkewTerms(v, -0.5, so3LeftJacobianInverseCoefficient(v.norm()));
}

/// Jr(v)^{-1} = Jl(-v)^{-1}: d log(exp(v) exp(e))/de at e = 0.
inline Mat3 so3RightJacobianInverse(const Vec3& v) noexcept {
  return so3LeftJacobianInverse(-v);
}

/// exp(v) and the coefficients of Jl(v) = I + a [v]x + b [v]x², given θ = |v| (rad) and the sin
/// and cos of θ/2: the
/// quaternion spline needs both for each of its three factors at every sample (the hot path of
/// Trajectory::sample), and keeps Jacobians as such polynomials in [v]x to avoid 3x3 products.
inline void so3ExpAndLeftJacobianCoefficients(const Vec3& v, double theta, const SinCos& h, Quat& q, double& a,
                                              double& b) noexcept {
  double sincHalf = 0.0;
  if (theta < so3detail::kSeriesAngle) {
    const double t2 = theta * theta;
    const double h2 = 0.25 * t2;
    // Multiplications by the reciprocals (folded at compile time): divisions by the
    // constants would stay divisions, four in a row on this path.
    sincHalf = 1.0 - h2 * (1.0 / 6.0) * (1.0 - h2 * (1.0 / 20.0) * (1.0 - h2 * (1.0 / 42.0)));
    b = 1.0 / 6.0 - t2 * (1.0 / 120.0 - t2 * (1.0 / 5040.0 - t2 * (1.0 / 362880.0)));
  } else {
    // One division for both coefficients: this runs three times per trajectory sample.
    const double inv = 1.0 / theta;
    sincHalf = 2.0 * h.s * inv;
    b = (theta - 2.0 * h.s * h.c) * (inv * inv * inv);
  }
  const double k = 0.5 * sincHalf;
  q = Quat(h.c, k * v.x(), k * v.y(), k * v.z());
  a = 0.5 * sincHalf * sincHalf;
}

/// The same for θ < kPolynomialAngle (1 rad) from θ² = |v|² alone: sinc(θ/2), cos(θ/2) and
/// (θ − sin θ)/θ³ by their Taylor polynomials, so no square root and no sin/cos evaluation.
/// The spline's factors are fractions of the rotation between neighbouring control points,
/// so this is the path of practically every sample (those two were most of the latency of
/// a trajectory sample). Truncation at θ = 1: first omitted terms (θ/2)¹⁶/17! of sinc(θ/2),
/// (θ/2)¹⁶/16! of the cosine and θ¹⁸/21! of b, all < 1e-18 relative.
inline void so3ExpAndLeftJacobianCoefficientsSmall(const Vec3& v, double t2, Quat& q, double& a, double& b) noexcept {
  const double h2 = 0.25 * t2;
  // Horner in h2 (θ²) with the coefficients ±1/n! folded at compile time.
  constexpr auto factorial = [](int n) {
    double f = 1.0;
    for (int i = 2; i <= n; ++i) f *= i;
    return f;
  };
  constexpr double s1 = -1.0 / factorial(3), s2 = 1.0 / factorial(5), s3 = -1.0 / factorial(7),
                   s4 = 1.0 / factorial(9), s5 = -1.0 / factorial(11), s6 = 1.0 / factorial(13),
                   s7 = -1.0 / factorial(15);
  constexpr double c1 = -1.0 / factorial(2), c2 = 1.0 / factorial(4), c3 = -1.0 / factorial(6),
                   c4 = 1.0 / factorial(8), c5 = -1.0 / factorial(10), c6 = 1.0 / factorial(12),
                   c7 = -1.0 / factorial(14);
  constexpr double b0 = 1.0 / factorial(3), b1 = -1.0 / factorial(5), b2 = 1.0 / factorial(7),
                   b3 = -1.0 / factorial(9), b4 = 1.0 / factorial(11), b5 = -1.0 / factorial(13),
                   b6 = 1.0 / factorial(15), b7 = -1.0 / factorial(17), b8 = 1.0 / factorial(19);
  const double sincHalf = 1.0 + h2 * (s1 + h2 * (s2 + h2 * (s3 + h2 * (s4 + h2 * (s5 + h2 * (s6 + h2 * s7))))));
  const double cosHalf = 1.0 + h2 * (c1 + h2 * (c2 + h2 * (c3 + h2 * (c4 + h2 * (c5 + h2 * (c6 + h2 * c7))))));
  b = b0 + t2 * (b1 + t2 * (b2 + t2 * (b3 + t2 * (b4 + t2 * (b5 + t2 * (b6 + t2 * (b7 + t2 * b8)))))));
  const double k = 0.5 * sincHalf;
  q = Quat(cosHalf, k * v.x(), k * v.y(), k * v.z());
  a = 0.5 * sincHalf * sincHalf;
}

/// The same with θ = |v| and sin/cos(θ/2) computed here.
inline void so3ExpAndLeftJacobianCoefficients(const Vec3& v, Quat& q, double& a, double& b) noexcept {
  const double theta = v.norm();
  so3ExpAndLeftJacobianCoefficients(v, theta, fastSinCos(0.5 * theta), q, a, b);
}

/// exp(v) and Jl(v) together (see so3ExpAndLeftJacobianCoefficients).
inline void so3ExpAndLeftJacobian(const Vec3& v, Quat& q, Mat3& Jl) noexcept {
  double a = 0.0;
  double b = 0.0;
  so3ExpAndLeftJacobianCoefficients(v, q, a, b);
  Jl = so3detail::identityPlusSkewTerms(v, a, b);
}

/// I + a [v]x + b [v]x² (the form of every SO(3) Jacobian above).
inline Mat3 so3SkewPolynomial(const Vec3& v, double a, double b) noexcept {
  return so3detail::identityPlusSkewTerms(v, a, b);
}

}  // namespace isc
