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
#include <array>

#include "control/math/types.hpp"
#include "control/parameters/parameter.hpp"
#include "control/trajectory/trajectory.hpp"
#include "control/trajectory/trajectory_editor.hpp"

namespace isc {

struct ForceCueParameters {
  Vec3 K_tau = Vec3::Constant(10.0);  ///< diagonal K_τ (N per unit of λ-rate, 1/s)
  double regularisation = 1e-6;       ///< ε of Q† = (QᵀQ + ε I)⁻¹ Qᵀ: finite when Q loses rank
  double maxForce = 30.0;             ///< N: each component clamped (device limit)

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<ForceCueParameters> parameters();
  /// Empty when valid, else "<key>: why".
  std::string validate() const;
};

struct ForceCue {
  Vec3 f = Vec3::Zero();             ///< N, on the three command DOFs
  Vec3 lambdaA = Vec3::Zero();       ///< Q† Π (1/s): the corrector's motion in command units
};

/// Q and Π over the control points firstMovable..n of `trajectory` (object frame).
/// gains: K_H (entries 0..n).
ForceCue forceCue(const Trajectory& trajectory, const std::array<double, kMaxControlPoints>& gains,
                  const ControlPointTwists& correction, int firstMovable, const ForceCueParameters& params) noexcept;

}  // namespace isc
