#pragma once
// scene.csv: the cell at 10 Hz for the pictures of a run (plot_run.py's scene figure at
// the run's events, the --animate animation, isc-view's planned trajectory): both arms'
// link points from the real model, the gripper, camera and estimated object frames, the
// planned trajectory's control points and its path, the pre-grasp pose it ends at,
// gripper and object projected into the camera (the simulated truth, normalised image
// coordinates) and every collision shape's frame. Everything in the gripper arm's base frame (m). Written off the loop.
#include <string>

#include "control/trajectory/trajectory.hpp"
#include "firmware/controller/controller_config.hpp"
#include "firmware/telemetry/telemetry_record.hpp"

namespace isc::tools {

/// Samples of the planned path in a row: u = k / kScenePathSegments, k = 0..kScenePathSegments.
inline constexpr int kScenePathSegments = 40;

/// The header line (no newline) for a trajectory of `controlPoints` control points and a
/// scene of `shapes` collision shapes (each shape's frame: shape_i_x … shape_i_qz, in the
/// order of scene.json's shapes).
std::string sceneCsvHeader(int controlPoints, int shapes);

/// One row ('\n' included): the telemetry row r (t, u, q, qc), the controller's trajectory
/// (object frame) with its filtered bT_o, and the simulated object's true pose.
std::string sceneCsvRow(const ControllerConfig& config, const TelemetryRecord& r, const Trajectory& trajectory,
                        const Pose& baseToObject, const Pose& trueObject);

}  // namespace isc::tools
