#pragma once
// The arm's reach: whether a flange pose's wrist centre is within the elbow's annulus,
// and the nearest pose whose wrist centre is. The corrector uses it to give a pose out of
// reach a defined cost instead of an IK failure (issue: "never produces NaN").
#include "control/math/types.hpp"
#include "control/robot/viper_model.hpp"

namespace isc {

struct ReachProjection {
  Pose flange;          ///< the pose moved so its wrist centre is inside the reach (orientation kept)
  double excess = 0.0;  ///< m: how far the wrist centre was outside (0 when inside)
  Vec3 inward = Vec3::Zero();  ///< unit direction (base frame) that reduces the excess
};

/// Wrist centre moved radially (in the plane of joints 2–3, about the shoulder point of
/// the nearer shoulder configuration) to within [|a2 − L| + margin, a2 + L − margin].
ReachProjection projectIntoReach(const ViperModel& model, const Pose& flange, double margin) noexcept;
/// The same in place: moves `flange` (its position only) and returns the excess; inward is
/// set when the excess is positive.
double projectIntoReach(const ViperModel& model, Pose& flange, double margin, Vec3& inward) noexcept;

}  // namespace isc
