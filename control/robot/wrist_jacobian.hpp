#pragma once
// The geometric Jacobian taken at the wrist centre instead of the flange. With a
// spherical wrist the axes of joints 4–6 pass through that point, so their linear
// columns vanish and the Jacobian is block lower-triangular:
//   J_w = [ A  0 ]   A = [z_i × (p_w − o_i)]  (linear, joints 1–3)
//         [ C  B ]   C = [z_0 z_1 z_2],  B = [z_3 z_4 z_5]  (angular)
// det J = det A · det B (moving the reference point multiplies J by a matrix of
// determinant 1), and J^-T g splits into two 3×3 solves: what the corrector needs
// 64 times a pass, at a fraction of a 6×6 factorisation.
#include <array>

#include "control/math/types.hpp"
#include "control/robot/viper_kinematics.hpp"

namespace isc {

struct WristCentreJacobian {
  Vec3 centre = Vec3::Zero();      ///< p_w, base frame (m)
  std::array<Vec3, 3> lever{};     ///< p_w − o_i for joints 1–3 (m)
  Mat3 A = Mat3::Zero();           ///< columns z_i × lever_i (m/rad)
  Mat3 B = Mat3::Zero();           ///< columns z_3, z_4, z_5
  Mat3 C = Mat3::Zero();           ///< columns z_0, z_1, z_2
  double detA = 0.0;               ///< m³; zero at the shoulder and elbow singularities
  double detB = 0.0;               ///< sin θ5 up to sign; zero at the wrist singularity

  /// z_k, the axis of joint k (0-based): the columns of C, then of B (not stored twice).
  Vec3 axis(int k) const noexcept { return k < 3 ? Vec3(C.col(k)) : Vec3(B.col(k - 3)); }
};

WristCentreJacobian wristCentreJacobian(const LinkFrames& frames) noexcept;

/// x = (x_v, x_ω) with J_wᵀ x = g in the damped least-squares sense, block by block:
/// x_ω = (B Bᵀ + μ² I)⁻¹ B g_ω, then x_v = (A Aᵀ + μ² I)⁻¹ A (g_v − Cᵀ x_ω). Exact
/// (J_w⁻ᵀ g) for μ = 0 away from singularities; each block stays bounded near its own
/// singular set. g: a joint-space covector (∂H/∂q); x: the matching wrench at the
/// wrist centre (force, torque), base frame. mu2 > 0.
Vec6 dampedTransposeSolve(const WristCentreJacobian& J, const JointVector& g, double mu2) noexcept;

/// The undamped J_w⁻ᵀ g by Cramer's rule on each block (Mᵀ x = h has x = (h_0 b×c +
/// h_1 c×a + h_2 a×b) / det M for M = [a b c]), reusing detA and detB: what the damped solve
/// gives for μ = 0, at half its cost. Only where both determinants are away from zero.
Vec6 transposeSolve(const WristCentreJacobian& J, const JointVector& g) noexcept;

}  // namespace isc
