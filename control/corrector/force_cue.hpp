#pragma once
// The integral force cue (Sect. III-D, eq. 16): the corrector's control-point velocities
// Π = [..., (ẋ_A,i, ω_A,i), ...] of the movable points projected onto the operator's
// command space through the pseudo-inverse of Q = [..., k_H,i Q_i, ...]:
//   f = K_τ Q† Π   (N)
// λ_A = Q† Π is the operator command that would move the control points the way the
// corrector does; the cue pushes the hand that way. An operator pushing into a
// constraint makes the corrector pull back, so λ_A opposes λ and the hand is pushed
// back (the paper writes −K_τ Q†Π with the opposite sign convention for Π). Π = 0 —
// in particular H = 0 along the remaining trajectory — gives f = 0.
//
// Q† is a least-squares inverse, and Π is not in Q's range (the corrector moves every
// point in 6 DOF), so which λ_A is "nearest" depends on how m/s and rad/s are compared.
// The pseudo-inverse is taken in the metric W = diag(I₃, ℓ² I₃) per point (ℓ =
// `rotation_length_m`): a rotation rate ω counts as the speed ℓ|ω| of a point ℓ from the
// control point, so
//   Q†_W = (QᵀWQ + εI)⁻¹ QᵀW.
// ℓ = 1 m (the default) is the unweighted Q† (QᵀQ + εI)⁻¹Qᵀ, the metric the corrector's
// own descent is steepest in (Π = −k_A ∇H with ∇H in 1/m and 1/rad alike), so that λ_A is
// that descent seen in the command space; docs/corrector.md ("The cue") has the argument and
// the experiments at ℓ = 0.15 m (issue #17 §2). What makes the three λ commensurate is Q
// itself: m_1, m_2, m_3 all turn the point at 1/‖P_s,i‖ rad/s (motion_directions.hpp).
#include <array>

#include "control/math/types.hpp"
#include "control/parameters/parameter.hpp"
#include "control/trajectory/trajectory.hpp"
#include "control/trajectory/trajectory_editor.hpp"

namespace isc {

struct ForceCueParameters {
  Vec3 K_tau = Vec3::Constant(10.0);  ///< diagonal K_τ (N per unit of λ-rate, 1/s)
  double regularisation = 1e-6;       ///< ε of Q†_W = (QᵀWQ + ε I)⁻¹ QᵀW: finite when Q loses rank
  /// ℓ (m) of the metric W = diag(I₃, ℓ² I₃): rad/s counted as m/s at ℓ. 1 m is the
  /// unweighted Q†; 0 ignores Π's rotations (λ_3, which has no linear part, is then 0).
  double rotationLength = 1.0;
  double maxForce = 30.0;             ///< N: each component clamped (device limit)

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<ForceCueParameters> parameters();
  /// Empty when valid, else "<key>: why".
  std::string validate() const;
};

struct ForceCue {
  Vec3 f = Vec3::Zero();             ///< N, on the three command DOFs
  Vec3 lambdaA = Vec3::Zero();       ///< Q†_W Π (1/s): the corrector's motion in command units
  /// The part of lambdaA that Π's angular rows (ω_A,i) contribute: Q†_W [0; ω_A]. Q†_W is
  /// linear, so lambdaA − lambdaAngular is the linear rows' (ẋ_A,i) part (issue #17 §2:
  /// which of the two a cue comes from). Unclamped, like lambdaA.
  Vec3 lambdaAngular = Vec3::Zero();
};

/// Q and Π over the control points firstMovable..n of `trajectory` (object frame).
/// gains: K_H (entries 0..n).
ForceCue forceCue(const Trajectory& trajectory, const std::array<double, kMaxControlPoints>& gains,
                  const ControlPointTwists& correction, int firstMovable, const ForceCueParameters& params) noexcept;

}  // namespace isc
