#pragma once
// Manipulability w = |det J| of the flange's geometric Jacobian and its analytic
// gradient dw/dq. With a spherical wrist det J factors as det(A) det(B): A the
// linear velocity of the wrist centre from joints 1–3, B = [z4 z5 z6] the wrist
// axes (moving the reference point to the wrist centre multiplies J by a matrix of
// determinant 1). Derivatives come from dz_i/dq_k = z_k x z_i (k < i), so no J^-1
// is ever formed and the gradient stays finite at the singularities themselves.
#include "control/math/types.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "control/robot/wrist_jacobian.hpp"

namespace isc {

struct Manipulability {
  double det = 0.0;                           ///< signed det J (m^3)
  double w = 0.0;                             ///< |det J| (m^3)
  JointVector gradient = JointVector::Zero(); ///< dw/dq (m^3/rad); the one-sided value for det >= 0 at det = 0
};

/// Signed determinant of the flange Jacobian, from the factorisation (no LU).
double jacobianDeterminant(const LinkFrames& frames) noexcept;

Manipulability manipulability(const LinkFrames& frames) noexcept;
/// The same from the wrist-centre Jacobian of those frames, when the caller has it.
Manipulability manipulability(const WristCentreJacobian& J) noexcept;
Manipulability manipulability(const ViperModel& model, const JointVector& q) noexcept;

}  // namespace isc
