#pragma once
// The one place where ViSP's poses meet the firmware's record (docs/vision.md, "The two
// traps"). ViSP's vpQuaternionVector is stored and constructed x, y, z, w; the writer's
// isc_vision_pose holds w, x, y, z with w >= 0. Passing a vpQuaternionVector's four
// numbers straight into isc_vision_pose::q turns every rotation into another one (and
// the writer cannot tell: the norm is still 1), so every conversion goes through here.
// A matrix becomes a quaternion by pose_record.hpp's rule (Shepperd's method, then w >= 0):
// ViSP's own vpQuaternionVector(vpRotationMatrix) goes through θu and loses digits near π.
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpQuaternionVector.h>
#include <visp3/core/vpTranslationVector.h>

#include "tools/visp_tracker/pose_record.hpp"

namespace isc::visp {

/// cMx as ViSP estimates it → the record (translation m; q = w, x, y, z, w >= 0).
isc_vision_pose toRecord(const vpHomogeneousMatrix& cMx);
/// A translation and a ViSP quaternion (x, y, z, w, any sign, normalised here) → the record.
isc_vision_pose toRecord(const vpTranslationVector& t, const vpQuaternionVector& q);
/// The record → ViSP.
vpHomogeneousMatrix toHomogeneousMatrix(const isc_vision_pose& pose);
/// The record's rotation as ViSP's quaternion (x, y, z, w).
vpQuaternionVector toQuaternionVector(const isc_vision_pose& pose);

/// isc::Pose (the firmware's and the simulators' type) ↔ ViSP.
vpHomogeneousMatrix toHomogeneousMatrix(const Pose& pose);
Pose toPose(const vpHomogeneousMatrix& M);

}  // namespace isc::visp
