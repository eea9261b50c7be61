#pragma once
// Operator motion directions of a control point, Q_i = [m_1,i m_2,i m_3,i] of eq. (6)-(7), read
// as in the notes (from Abi-Farraj et al., IROS 2016). Object frame, object origin O_O = 0.
//
// Each column is a twist of the control point's pose (x_i, p_i): rows 0-2 the linear velocity of
// x_i (m/s), rows 3-5 the angular velocity of p_i (rad/s), both in the object frame, per unit λ.
// With P_s,i = O_O - x_i and s_i = P_s,i / ‖P_s,i‖:
//   m_1 = [ (e_y × x_i) / ‖P_s,i‖ ; e_y / ‖P_s,i‖ ]   rigid rotation about the object's y axis
//   m_2 = [ (e_x × x_i) / ‖P_s,i‖ ; e_x / ‖P_s,i‖ ]   rigid rotation about the object's x axis
//   m_3 = [ 0 ; s_i / ‖P_s,i‖ ]                      rotation about the line of sight
// m_1, m_2 are one rigid rotation of the whole pose about an axis through O_O, with angular rate
// 1/‖P_s,i‖ rad/s, so that the linear speed is at most 1 m/s (exactly 1 when x_i ⊥ axis): the
// point slides on the sphere of radius ‖P_s,i‖ and a gripper pointing at O_O keeps pointing at it.
// m_3 is the rigid rotation about the third axis through O_O, s_i, at the same rate (the point,
// on that axis, does not move). The printed eq. (7) has m_3 = [0; s_i], 1 rad/s per unit λ:
// 1/‖P_s,i‖ ≈ 6.7 times slower than m_1, m_2 at the pre-grasp radius 0.15 m, so λ_3 was not
// commensurate with λ_1, λ_2 — a roll of the corrector's of a given rate came out 6.7 times larger
// in λ_A = Q†Π than a tilt of the same rate, and the cue's largest component was f_3 in every push
// of both experiments (issue #17 §2, docs/corrector.md "The cue"). With one rate for all three,
// a unit of λ turns the pose by the same angle whichever direction it is on.
// (e_y × x_i = s_i × e_y ‖P_s,i‖, the notes' form.) Sign: +λ_1 turns the pose positively about +y_O,
// +λ_2 about +x_O, +λ_3 about +s_i (right-hand rule). This differs from the printed eq. (7) for m_1
// alone: its linear part −[s_i]× e_y = e_y × s_i turns the point about −y_O, while its m_2,
// [s_i]× e_x, turns it about +x_O as here. One right-hand convention for both is kept; the notes
// leave the signs as a convention of which way +λ goes, and only the direction of λ_1 on the
// device changes (the cue f_1 = K_τ (Q†Π)_1 changes with it, so the feel does not).
#include <Eigen/Core>

#include "control/math/types.hpp"

namespace isc {

using MotionDirectionMatrix = Eigen::Matrix<double, 6, 3>;

/// Q_i for a control point at x_i (m, object frame). Within 1e-6 m of the object origin the
/// directions are undefined; Q_i = 0 there, so the operator simply cannot move that point.
MotionDirectionMatrix motionDirections(const Vec3& x) noexcept;

/// Velocity commanded by the operator on control point i, eq. (6).
struct ControlPointTwist {
  Vec3 linear = Vec3::Zero();   ///< ẋ_i (m/s), object frame
  Vec3 angular = Vec3::Zero();  ///< ω_i (rad/s), object frame (p_i ← exp(ω_i dt) p_i)
};

/// ẋ_H,i, ω_H,i = k_H,i Q_i λ (eq. 6); λ is dimensionless (scaled device displacement K_λ y_M).
ControlPointTwist operatorTwist(const Vec3& x, double gain, const Vec3& lambda) noexcept;

}  // namespace isc
