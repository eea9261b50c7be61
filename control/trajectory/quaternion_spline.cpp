#include "control/trajectory/quaternion_spline.hpp"

#include <cmath>

#include "control/math/fast_trig.hpp"
#include "control/math/so3.hpp"

namespace isc {

namespace {

bool normalisable(const Quat& q) noexcept {
  const double n2 = q.coeffs().squaredNorm();
  return std::isfinite(n2) && n2 > 1e-12;
}

}  // namespace

QuaternionSpline::QuaternionSpline(int controlPointCount) noexcept : knots_(controlPointCount) {
  for (std::size_t i = 0; i < p_.size(); ++i) {
    p_[i] = Quat::Identity();
    R_[i] = Mat3::Identity();
    omega_[i].setZero();
    omegaWorld_[i].setZero();
    inverseJacobianCoefficient_[i] = so3LeftJacobianInverseCoefficient(0.0);
  }
}

bool QuaternionSpline::setControlPoints(std::span<const Quat> points) noexcept {
  const auto count = static_cast<int>(points.size());
  if (count < kMinControlPoints || count > kMaxControlPoints) return false;
  for (const Quat& q : points) {
    if (!normalisable(q)) return false;
  }
  knots_ = ClampedUniformKnots(count);
  for (std::size_t i = 0; i < points.size(); ++i) {
    Quat q = points[i].normalized();
    if (i > 0 && p_[i - 1].dot(q) < 0.0) q.coeffs() = -q.coeffs();
    p_[i] = q;
    R_[i] = q.toRotationMatrix();
  }
  for (int m = 1; m < count; ++m) refreshRelative(m);
  return true;
}

bool QuaternionSpline::setControlPoint(int i, const Quat& q) noexcept {
  if (!normalisable(q) || i < 0 || i > knots_.lastIndex()) return false;
  const auto k = static_cast<std::size_t>(i);
  p_[k] = q.normalized();
  if (i > 0 && p_[k - 1].dot(p_[k]) < 0.0) p_[k].coeffs() = -p_[k].coeffs();
  R_[k] = p_[k].toRotationMatrix();
  // A flip of p_i can break the hemisphere of the followers; flipping them changes no rotation.
  for (std::size_t m = k + 1; m < static_cast<std::size_t>(knots_.controlPointCount()); ++m) {
    if (p_[m - 1].dot(p_[m]) < 0.0) p_[m].coeffs() = -p_[m].coeffs();
  }
  if (i > 0) refreshRelative(i);
  if (i < knots_.lastIndex()) refreshRelative(i + 1);
  return true;
}

void QuaternionSpline::refreshRelative(int m) noexcept {
  const auto k = static_cast<std::size_t>(m);
  omega_[k] = so3Log(p_[k - 1].conjugate() * p_[k]);
  omegaWorld_[k] = R_[k - 1] * omega_[k];
  omegaSquaredNorm_[k] = omega_[k].squaredNorm();
  inverseJacobianCoefficient_[k] = so3LeftJacobianInverseCoefficient(omega_[k].norm());
}

Quat QuaternionSpline::orientation(const SplineBasis& c) const noexcept {
  const auto first = static_cast<std::size_t>(c.firstIndex());
  Quat q = p_[first];
  for (std::size_t k = 1; k < kActivePoints; ++k) q = q * so3Exp(c.value[k] * omega_[first + k]);
  return q.normalized();
}

Vec3 QuaternionSpline::angularVelocity(const SplineBasis& c) const noexcept {
  // d/du exp(B̃ ω) = exp(B̃ ω)[dB̃/du ω]x, and exp(B̃ ω) leaves ω fixed, so each factor adds
  // dB̃_k/du ω_k seen from the frame P_{k-1} it acts in.
  const auto first = static_cast<std::size_t>(c.firstIndex());
  Quat P = p_[first];
  Vec3 w = c.first[1] * (R_[first] * omega_[first + 1]);
  for (std::size_t k = 2; k < kActivePoints; ++k) {
    P = P * so3Exp(c.value[k - 1] * omega_[first + k - 1]);
    w += c.first[k] * (P * omega_[first + k]);
  }
  return w;
}

void QuaternionSpline::evaluate(const SplineBasis& c, Quat& q, Mat3& R,
                                OrientationSensitivity& out) const noexcept {
  const auto first = static_cast<std::size_t>(c.firstIndex());
  Quat P = p_[first];
  out.frame[1] = Quat::Identity();  // P_0 = q_0: no frame change
  // Factor k: exp(B̃_k ω_k) = A with Jl(B̃_k ω_k) = I + ja S + jb S², S = [B̃_k ω_k]x.
  const auto applyFactor = [&](std::size_t k, const Quat& A, double ja, double jb) {
    const std::size_t m = first + k;
    const double b = c.value[k];
    // Jl(bω) = I + (ja b) S + (jb b²) S², Jl(ω)⁻¹ = I - ½ S + d S², S = [ω]x, S³ = -|ω|² S.
    const double a1 = ja * b;
    const double b1 = jb * b * b;
    const double a2 = -0.5;
    const double b2 = inverseJacobianCoefficient_[m];
    const double t2 = omegaSquaredNorm_[m];
    out.weight[k] = b;
    out.alpha[k] = b * (a1 + a2 - t2 * (a1 * b2 + a2 * b1));
    out.beta[k] = b * (b1 + b2 + a1 * a2 - t2 * b1 * b2);
    out.axis[k] = omegaWorld_[m];
    if (k > 1) out.frame[k] = P * p_[m - 1].conjugate();
    P = P * A;
  };
  // |B̃_k ω_k|² from the cached |ω_k|²: no vector formed before the path is chosen.
  std::array<double, kActivePoints> vv{};
  bool small = true;
  for (std::size_t k = 1; k < kActivePoints; ++k) {
    vv[k] = c.value[k] * c.value[k] * omegaSquaredNorm_[first + k];
    small = small && vv[k] < so3detail::kPolynomialAngle * so3detail::kPolynomialAngle;
  }
  if (small) {
    // The usual case: each factor by its polynomials from |v|² (so3ExpAndLeftJacobianCoefficientsSmall),
    // used as soon as it is formed, in registers (docs/timing.md, "Store forwarding").
    for (std::size_t k = 1; k < kActivePoints; ++k) {
      Quat A;
      double ja = 0.0;
      double jb = 0.0;
      so3ExpAndLeftJacobianCoefficientsSmall(c.value[k] * omega_[first + k], vv[k], A, ja, jb);
      applyFactor(k, A, ja, jb);
    }
  } else {
    // The three factors are independent: computing them first lets their square roots and
    // divisions overlap instead of queueing behind the chain of products, and their sin/cos
    // pairs go through the batched (SIMD) kernel in one call.
    constexpr int kFactors = kActivePoints - 1;
    std::array<double, kActivePoints> theta{};
    std::array<double, kFactors> half{};
    for (std::size_t k = 1; k < kActivePoints; ++k) {
      theta[k] = std::sqrt(vv[k]);
      half[k - 1] = 0.5 * theta[k];
    }
    std::array<double, kFactors> sinHalf{};
    std::array<double, kFactors> cosHalf{};
    fastSinCos<kFactors>(half.data(), sinHalf.data(), cosHalf.data());
    std::array<Quat, kActivePoints> A;
    std::array<double, kActivePoints> ja{};
    std::array<double, kActivePoints> jb{};
    for (std::size_t k = 1; k < kActivePoints; ++k) {
      so3ExpAndLeftJacobianCoefficients(c.value[k] * omega_[first + k], theta[k], SinCos{sinHalf[k - 1], cosHalf[k - 1]},
                                        A[k], ja[k], jb[k]);
    }
    for (std::size_t k = 1; k < kActivePoints; ++k) applyFactor(k, A[k], ja[k], jb[k]);
  }
  // P is a product of unit quaternions, |P|² = 1 + ε with ε ~ 1e-15: one Newton step for
  // 1/|P|, (3 − |P|²)/2, is exact to O(ε²) — unit to rounding without the square root and
  // division that ended this chain.
  // Component by component: the product leaves P in two halves, which coeffs() would read
  // back whole (docs/timing.md, "Store forwarding").
  const double n2 = (P.w() * P.w() + P.x() * P.x()) + (P.y() * P.y() + P.z() * P.z());
  const double scale = 1.5 - 0.5 * n2;
  q = Quat(scale * P.w(), scale * P.x(), scale * P.y(), scale * P.z());
  R = q.toRotationMatrix();
}

void OrientationSensitivity::transposeTimes(const Vec3& g, std::array<Vec3, kActivePoints>& out) const noexcept {
  // G_kᵀ g = (B̃ I − α S + β S²) C_kᵀ g, S = [ω^w]x antisymmetric; ∂η/∂δθ_{j-3} = I − G_1,
  // ∂η/∂δθ_{j-3+k} = G_k − G_{k+1}, ∂η/∂δθ_j = G_3.
  out[0] = g;
  for (std::size_t k = 1; k < kActivePoints; ++k) {
    const Vec3 h = k == 1 ? g : Vec3(frame[k].conjugate() * g);
    const Vec3 sh = axis[k].cross(h);
    const Vec3 Gh = weight[k] * h - alpha[k] * sh + beta[k] * axis[k].cross(sh);
    out[k - 1] -= Gh;
    out[k] = Gh;
  }
}

Mat3 OrientationSensitivity::block(int k) const noexcept {
  const auto G = [this](std::size_t i) -> Mat3 {
    const Mat3 X = so3SkewPolynomial(axis[i], alpha[i], beta[i]) - (1.0 - weight[i]) * Mat3::Identity();
    return i == 1 ? X : Mat3(frame[i].toRotationMatrix() * X);
  };
  const auto i = static_cast<std::size_t>(k);
  if (i == 0) return Mat3::Identity() - G(1);
  if (i + 1 < kActivePoints) return G(i) - G(i + 1);
  return G(i);
}

}  // namespace isc
