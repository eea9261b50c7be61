#pragma once
// Where everything in the cell is for one telemetry row, from the real Viper model's link
// frames (control/robot, linkFrames): both arms' link origins, the gripper and camera
// frames, each collision shape's world pose. isc-sim's scene files and isc-view's 3D view
// both come from here, so the pictures and the page show the firmware's own kinematics.
// Everything in the gripper arm's base frame (m). Tools only.
#include <array>

#include "control/robot/viper_kinematics.hpp"
#include "firmware/controller/controller_config.hpp"

namespace isc::tools {

/// Base, the six DH frame origins, the flange and the tool (gripper or camera): 9 points.
using ArmPoints = std::array<Vec3, 9>;

struct CellPose {
  LinkFrames gripperFrames;  ///< in the gripper arm's base frame (= the reference frame)
  LinkFrames cameraFrames;   ///< in the camera arm's own base frame
  ArmPoints gripperArm{};
  ArmPoints cameraArm{};
  Pose gripper;  ///< bT_g: flange · fT_g
  Pose camera;   ///< bT_c: camera base · flange · eMc
};

/// The pose of both arms at measured joints q (gripper arm) and qc (camera arm), rad.
CellPose cellPose(const ControllerConfig& config, const JointVector& q, const JointVector& qc);

/// A collision shape's frame in the reference frame: base_T_shape for the world's, the
/// carrying link's frame (0: the arm's base, 1..6, 7: the flange) times the placement.
Pose shapeWorldPose(const ControllerConfig& config, const CollisionShape& shape, const CellPose& pose);

}  // namespace isc::tools
