#include "tools/common/cell_pose.hpp"

#include <algorithm>

namespace isc::tools {

namespace {

ArmPoints armPoints(const LinkFrames& f, const Pose& base, const Pose& tool) {
  ArmPoints points{};
  points[0] = base.p;
  for (std::size_t i = 0; i < f.frame.size(); ++i) points[i + 1] = base * f.frame[i].p;
  points[8] = base * (f.flange() * tool).p;
  return points;
}

Pose linkFrame(const LinkFrames& f, int link) {
  return link <= 0 ? Pose{} : f.frame[static_cast<std::size_t>(std::min(link, 7) - 1)];
}

}  // namespace

CellPose cellPose(const ControllerConfig& c, const JointVector& q, const JointVector& qc) {
  CellPose out;
  linkFrames(*c.gripperArm, q, out.gripperFrames);
  linkFrames(*c.cameraArm, qc, out.cameraFrames);
  out.gripperArm = armPoints(out.gripperFrames, Pose{}, c.corrector.flangeToGripper);
  out.cameraArm = armPoints(out.cameraFrames, c.cameraArmBase, c.cameraServo.flangeToCamera);
  out.gripper = out.gripperFrames.flange() * c.corrector.flangeToGripper;
  out.camera = c.cameraArmBase * out.cameraFrames.flange() * c.cameraServo.flangeToCamera;
  return out;
}

Pose shapeWorldPose(const ControllerConfig& c, const CollisionShape& s, const CellPose& pose) {
  switch (s.owner) {
    case ShapeOwner::kWorld: return s.placement;
    case ShapeOwner::kGripperArm: return linkFrame(pose.gripperFrames, s.link) * s.placement;
    case ShapeOwner::kCameraArm: return c.cameraArmBase * linkFrame(pose.cameraFrames, s.link) * s.placement;
  }
  return s.placement;
}

}  // namespace isc::tools
