#pragma once
// isc::Pose ↔ the writer's record isc_vision_pose (translation m; q = w, x, y, z with
// w >= 0), without ViSP: the rule every conversion to the record follows, in one place.
// visp_pose_conversion.hpp builds ViSP's types on it (docs/vision.md, "The two traps").
//
// A rotation is converted from its matrix by Shepperd's method (the largest of the four
// squared components first, so no branch divides by a small number, ±π included), then
// its sign fixed: w > 0, or for a half turn (|w| <= 1e-12, where the sign of w is rounding
// noise) the largest of x, y, z > 0, so a rotation always gives the same four numbers
// (±π alike) and record → matrix → record is exact to rounding.
#include "control/math/types.hpp"
#include "drivers/vision_shm/isc_vision_writer.h"

namespace isc::visp {

/// The canonical unit quaternion (w, x, y, z; the sign rule above) of a rotation matrix
/// given row-major; the matrix is assumed orthonormal.
void quaternionFromRotation(const double R[3][3], double q[4]) noexcept;
/// Normalises q (w, x, y, z) and applies the sign rule.
void canonicalQuaternion(double q[4]) noexcept;

/// isc::Pose → the record.
isc_vision_pose toRecord(const Pose& pose) noexcept;
/// The record → isc::Pose (rotation matrix from the unit quaternion).
Pose toPose(const isc_vision_pose& pose) noexcept;

}  // namespace isc::visp
