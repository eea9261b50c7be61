#pragma once
// What isc-view poses and draws the cell with: a system config's controller part (the
// real Viper models, both bases, flange-to-gripper and flange-to-camera, the collision
// shapes), overridden by a replay's scene.json where isc-sim wrote the run's own (so a run
// made with another config or scenario is drawn as it ran). Start-up only; may throw.
#include <optional>

#include "firmware/config/system_config.hpp"
#include "tools/common/scene_json.hpp"

namespace isc::view {

using tools::Json;

struct ViewGeometry {
  ControllerConfig config;
  double halfFieldOfView = 0.6;   ///< tan of the camera's half field of view (normalised image units)
  std::optional<Pose> trueObject; ///< the simulated object (scene.json object_pose); else estimated per row
  Json scene;                     ///< /api/scene: the geometry as tools/common/scene_json.hpp writes it
};

/// The geometry from `system` alone (live, or a folder without scene.json).
ViewGeometry viewGeometry(const SystemConfig& system);
/// The same with a scene.json's keys taking precedence. Throws std::runtime_error naming
/// the key when one is present but malformed.
ViewGeometry viewGeometry(const SystemConfig& system, const Json& sceneJson);

/// Inverse of tools::poseJson; throws std::runtime_error naming `what`.
Pose poseFromJson(const Json& j, const std::string& what);

}  // namespace isc::view
