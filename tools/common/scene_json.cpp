#include "tools/common/scene_json.hpp"

namespace isc::tools {

Json pointJson(const Vec3& p) {
  return Json::array({p.x(), p.y(), p.z()});
}

Json poseJson(const Pose& pose) {
  Quat q(pose.R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one sign, so equal poses print equal
  return Json{{"position", pointJson(pose.p)}, {"quaternion", Json::array({q.w(), q.x(), q.y(), q.z()})}};
}

const char* shapeKindName(ShapeKind kind) noexcept {
  switch (kind) {
    case ShapeKind::kSphere: return "sphere";
    case ShapeKind::kCapsule: return "capsule";
    case ShapeKind::kBox: return "box";
    case ShapeKind::kConvexHull: return "hull";
  }
  return "unknown";
}

const char* shapeOwnerName(ShapeOwner owner) noexcept {
  switch (owner) {
    case ShapeOwner::kGripperArm: return "gripper_arm";
    case ShapeOwner::kCameraArm: return "camera_arm";
    case ShapeOwner::kWorld: return "world";
  }
  return "unknown";
}

Json shapeJson(const CollisionShape& s) {
  Json j;
  j["kind"] = shapeKindName(s.kind);
  j["owner"] = shapeOwnerName(s.owner);
  j["link"] = s.link;
  j["placement"] = poseJson(s.placement);
  j["radius"] = s.radius;
  switch (s.kind) {
    case ShapeKind::kSphere: break;
    case ShapeKind::kCapsule:
      j["a"] = pointJson(s.segment_a);
      j["b"] = pointJson(s.segment_b);
      break;
    case ShapeKind::kBox: j["half_extents"] = pointJson(s.half_extents); break;
    case ShapeKind::kConvexHull: {
      Json v = Json::array();
      for (int i = 0; i < s.vertex_count; ++i) v.push_back(pointJson(s.vertices[static_cast<std::size_t>(i)]));
      j["vertices"] = std::move(v);
      break;
    }
  }
  return j;
}

Json shapesJson(const CollisionScene& scene) {
  Json all = Json::array();
  for (int i = 0; i < scene.shape_count; ++i) all.push_back(shapeJson(scene.shapes[static_cast<std::size_t>(i)]));
  return all;
}

namespace {
Json joints(const JointVector& v) {
  Json a = Json::array();
  for (int i = 0; i < 6; ++i) a.push_back(v[i]);
  return a;
}
}  // namespace

Json jointLimitsJson(const JointLimits& limits, const JointVector& band) {
  return Json{{"lower", joints(limits.lower)},
              {"upper", joints(limits.upper)},
              {"margin", joints(limits.margin)},
              {"band", joints(band)}};
}

Json viperModelJson(const ViperModel& model) {
  Json rows = Json::array();
  for (int i = 0; i < 6; ++i) {
    const DhRow& r = model.dh(i);
    rows.push_back(Json{{"a", r.a}, {"d", r.d}, {"alpha", r.alpha}, {"theta_offset", r.theta_offset}});
  }
  return Json{{"dh", std::move(rows)}, {"flange_d", model.flangeOffset()}};
}

Json cellGeometryJson(const ControllerConfig& c, double halfFieldOfView) {
  Json j;
  j["gripper_arm_base"] = poseJson(Pose{});
  j["camera_arm_base"] = poseJson(c.cameraArmBase);
  j["flange_to_gripper"] = poseJson(c.corrector.flangeToGripper);
  j["flange_to_camera"] = poseJson(c.cameraServo.flangeToCamera);
  j["camera_half_fov"] = halfFieldOfView;
  j["shapes"] = shapesJson(c.scene);
  Json limits;
  if (c.gripperArm) limits["gripper_arm"] = jointLimitsJson(c.gripperArm->limits(), c.costs.joint_limits.q_th);
  if (c.cameraArm) limits["camera_arm"] = jointLimitsJson(c.cameraArm->limits(), JointVector::Zero());
  j["joint_limits"] = std::move(limits);
  j["approach_distance_m"] = c.trajectory.approachDistance;
  Json models;
  if (c.gripperArm) models["gripper_arm"] = viperModelJson(*c.gripperArm);
  if (c.cameraArm) models["camera_arm"] = viperModelJson(*c.cameraArm);
  j["robot_models"] = std::move(models);
  return j;
}

}  // namespace isc::tools
