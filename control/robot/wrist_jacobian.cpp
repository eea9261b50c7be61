#include "control/robot/wrist_jacobian.hpp"

namespace isc {
namespace {

/// (M Mᵀ + μ² I)⁻¹ M h: the damped solve of Mᵀ x = h. The 3×3 normal matrix is
/// symmetric positive definite for μ² > 0; its adjugate is six cofactors, a third of
/// what a generic factorisation costs here (and no call).
Vec3 dampedSolve(const Mat3& M, const Vec3& h, double mu2) noexcept {
  const Mat3 N = M * M.transpose();
  const double n00 = N(0, 0) + mu2, n11 = N(1, 1) + mu2, n22 = N(2, 2) + mu2;
  const double n01 = N(0, 1), n02 = N(0, 2), n12 = N(1, 2);
  const double c00 = n11 * n22 - n12 * n12;
  const double c01 = n02 * n12 - n01 * n22;
  const double c02 = n01 * n12 - n02 * n11;
  const double c11 = n00 * n22 - n02 * n02;
  const double c12 = n01 * n02 - n00 * n12;
  const double c22 = n00 * n11 - n01 * n01;
  const double inverseDet = 1.0 / (n00 * c00 + n01 * c01 + n02 * c02);
  const Vec3 b = M * h;
  return inverseDet * Vec3(c00 * b.x() + c01 * b.y() + c02 * b.z(), c01 * b.x() + c11 * b.y() + c12 * b.z(),
                           c02 * b.x() + c12 * b.y() + c22 * b.z());
}

/// Mᵀ x = h for M with determinant 1 / inverseDet (Cramer). Inlined: two calls per sample.
[[gnu::always_inline]] inline Vec3 inverseTransposeTimes(const Mat3& M, double inverseDet, const Vec3& h) noexcept {
  const Vec3 a = M.col(0), b = M.col(1), c = M.col(2);
  return (h.x() * b.cross(c) + h.y() * c.cross(a) + h.z() * a.cross(b)) * inverseDet;
}

}  // namespace

WristCentreJacobian wristCentreJacobian(const LinkFrames& frames) noexcept {
  WristCentreJacobian J;
  // Frames 4, 5 and 6 share their origin, the wrist centre.
  J.centre = frames.frame[3].p;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const Vec3 z = frames.jointAxis(i);
    J.lever[k] = J.centre - frames.jointOrigin(i);
    J.A.col(i) = z.cross(J.lever[k]);
    J.C.col(i) = z;
    J.B.col(i) = frames.jointAxis(i + 3);
  }
  J.detA = J.A.col(0).dot(J.A.col(1).cross(J.A.col(2)));
  J.detB = J.B.col(0).dot(J.B.col(1).cross(J.B.col(2)));
  return J;
}

Vec6 dampedTransposeSolve(const WristCentreJacobian& J, const JointVector& g, double mu2) noexcept {
  Vec6 x;
  x.tail<3>() = dampedSolve(J.B, g.tail<3>(), mu2);
  x.head<3>() = dampedSolve(J.A, g.head<3>() - J.C.transpose() * x.tail<3>(), mu2);
  return x;
}

}  // namespace isc

namespace isc {

Vec6 transposeSolve(const WristCentreJacobian& J, const JointVector& g) noexcept {
  // Both reciprocals up front: the two divisions overlap instead of ending each block's
  // chain (the second block waits for the first's answer).
  const double inverseDetB = 1.0 / J.detB;
  const double inverseDetA = 1.0 / J.detA;
  Vec6 x;
  x.tail<3>() = inverseTransposeTimes(J.B, inverseDetB, g.tail<3>());
  x.head<3>() = inverseTransposeTimes(J.A, inverseDetA, g.head<3>() - J.C.transpose() * x.tail<3>());
  return x;
}

}  // namespace isc
