#pragma once
// The cell's geometry as JSON, for the pictures that explain a run (isc-sim's scene.json,
// isc-view's /api/scene): poses, collision shapes, joint limits and bands. One writer, so
// the plotter and the browser page read the same keys. Tools only, never the loop.
#include <nlohmann/json.hpp>

#include "control/costs/collision_cost.hpp"
#include "control/robot/joint_limits.hpp"
#include "firmware/controller/controller_config.hpp"

namespace isc::tools {

using Json = nlohmann::ordered_json;

/// [x, y, z] (m).
Json pointJson(const Vec3& p);
/// {"position": [x, y, z] (m), "quaternion": [w, x, y, z]} (unit, w >= 0).
Json poseJson(const Pose& pose);
/// "box", "capsule", "sphere" or "hull"; owner "world", "gripper_arm" or "camera_arm".
const char* shapeKindName(ShapeKind kind) noexcept;
const char* shapeOwnerName(ShapeOwner owner) noexcept;
/// One collision shape in its own frame: kind, owner, link, placement (link_T_shape or
/// base_T_shape), radius and the kind's geometry (a/b, half_extents, vertices), m.
Json shapeJson(const CollisionShape& shape);
/// Every shape of the scene, in order (the order of [[costs.collision.shape]]).
Json shapesJson(const CollisionScene& scene);
/// {"lower": [...], "upper": [...], "margin": [...], "band": [...]} (rad): the hard
/// limits, the never-commanded margin and the joint-limit cost's band q_th (eq. 18).
Json jointLimitsJson(const JointLimits& limits, const JointVector& band);
/// The arm's model as its standard DH rows {a, d, alpha, theta_offset} (m, rad) and the
/// flange offset flange_d (m): what isc-view poses a replay's arms with.
Json viperModelJson(const ViperModel& model);
/// The static geometry of the cell from a controller config: both arms' bases (the gripper
/// arm's is the reference frame), flange-to-gripper and flange-to-camera, the collision
/// shapes, both arms' joint limits (the camera arm has no cost band: zeros) and the
/// camera's half field of view (tan, normalised image units), both arms' models.
Json cellGeometryJson(const ControllerConfig& config, double halfFieldOfView);

}  // namespace isc::tools
