#pragma once
// Initial trajectories γ0, η0 (Sect. III-B): from the current gripper pose to the pre-grasp
// pose, aligned with the object at distance r. Object frame throughout.
#include "control/math/types.hpp"
#include "control/trajectory/trajectory.hpp"
#include "control/trajectory/trajectory_parameters.hpp"

namespace isc {

/// oT_g of the pre-grasp pose: position r · axis (m); z_G = -axis (pointing at the object
/// origin); x_G = x_O projected orthogonal to z_G and normalised (y_O instead when x_O is within
/// ~0.6° of the axis, where that projection has no direction); y_G = z_G × x_G.
/// For the default axis +z_O this is z_G = -z_O, x_G = x_O. axis must be unit.
Pose preGraspPose(const Vec3& approachAxis, double approachDistance) noexcept;

/// γ0, η0 with params.controlPointCount control points from start = oT_g(now) to the pre-grasp
/// pose: control point i sits at the Greville abscissa t_i = (u_{i+1} + u_{i+2} + u_{i+3}) / 3,
/// x_i = start + t_i (goal - start) and p_i = slerp(start, goal, t_i). By the linear precision of
/// B-splines γ0(u) = start + u (goal - start) exactly: a straight line at constant speed in u.
/// The slerp takes the short way (hemisphere-consistent). params must be valid.
Trajectory initialTrajectory(const Pose& start, const TrajectoryParameters& params) noexcept;

}  // namespace isc
