#include "tools/view/view_geometry.hpp"

#include <stdexcept>

#include "drivers/sim/sim_cell.hpp"

namespace isc::view {

namespace {

double number(const Json& j, const std::string& what) {
  if (!j.is_number()) throw std::runtime_error("scene.json: " + what + " is not a number");
  return j.get<double>();
}

Vec3 vec3(const Json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw std::runtime_error("scene.json: " + what + " is not [x, y, z]");
  return {number(j[0], what), number(j[1], what), number(j[2], what)};
}

CollisionShape shapeFromJson(const Json& j, const std::string& what) {
  if (!j.is_object() || !j.contains("kind") || !j.contains("owner")) {
    throw std::runtime_error("scene.json: " + what + " has no kind or owner");
  }
  CollisionShape s;
  const std::string kind = j["kind"].get<std::string>(), owner = j["owner"].get<std::string>();
  s.owner = owner == "world"         ? ShapeOwner::kWorld
            : owner == "gripper_arm" ? ShapeOwner::kGripperArm
            : owner == "camera_arm"  ? ShapeOwner::kCameraArm
                                     : throw std::runtime_error("scene.json: " + what + ".owner '" + owner + "'");
  s.link = static_cast<int>(number(j.value("link", Json(0)), what + ".link"));
  s.placement = poseFromJson(j.value("placement", tools::poseJson(Pose{})), what + ".placement");
  s.radius = number(j.value("radius", Json(0.0)), what + ".radius");
  if (kind == "sphere") {
    s.kind = ShapeKind::kSphere;
  } else if (kind == "capsule") {
    s.kind = ShapeKind::kCapsule;
    s.segment_a = vec3(j.value("a", Json()), what + ".a");
    s.segment_b = vec3(j.value("b", Json()), what + ".b");
  } else if (kind == "box") {
    s.kind = ShapeKind::kBox;
    s.half_extents = vec3(j.value("half_extents", Json()), what + ".half_extents");
  } else if (kind == "hull") {
    s.kind = ShapeKind::kConvexHull;
    const Json& v = j.value("vertices", Json::array());
    if (!v.is_array() || v.size() > static_cast<std::size_t>(kMaxHullVertices)) {
      throw std::runtime_error("scene.json: " + what + ".vertices");
    }
    for (std::size_t i = 0; i < v.size(); ++i) s.vertices[i] = vec3(v[i], what + ".vertices");
    s.vertex_count = static_cast<int>(v.size());
  } else {
    throw std::runtime_error("scene.json: " + what + ".kind '" + kind + "'");
  }
  return s;
}

ViperModel modelFromJson(const Json& j, const JointLimits& limits, const std::string& what) {
  ViperParameters p;
  const Json& rows = j.value("dh", Json());
  if (!rows.is_array() || rows.size() != 6) throw std::runtime_error("scene.json: " + what + ".dh is not six rows");
  for (std::size_t i = 0; i < 6; ++i) {
    p.dh[i] = {number(rows[i].value("a", Json()), what + ".dh.a"), number(rows[i].value("d", Json()), what + ".dh.d"),
               number(rows[i].value("alpha", Json()), what + ".dh.alpha"),
               number(rows[i].value("theta_offset", Json()), what + ".dh.theta_offset")};
  }
  p.flange_d = number(j.value("flange_d", Json()), what + ".flange_d");
  p.limits = limits;
  try {
    return ViperModel(p);
  } catch (const std::exception& e) {
    throw std::runtime_error("scene.json: " + what + ": " + e.what());
  }
}

JointLimits limitsFromJson(const Json& j, const JointLimits& fallback, const std::string& what) {
  if (!j.is_object()) return fallback;
  JointLimits l = fallback;
  for (const char* key : {"lower", "upper", "margin"}) {
    const Json& v = j.value(key, Json());
    if (!v.is_array() || v.size() != 6) throw std::runtime_error("scene.json: " + what + "." + key);
    JointVector& out = std::string(key) == "lower" ? l.lower : std::string(key) == "upper" ? l.upper : l.margin;
    for (int i = 0; i < 6; ++i) out[i] = number(v[static_cast<std::size_t>(i)], what + "." + key);
  }
  return l;
}

}  // namespace

Pose poseFromJson(const Json& j, const std::string& what) {
  if (!j.is_object() || !j.contains("position") || !j.contains("quaternion") || !j["quaternion"].is_array() ||
      j["quaternion"].size() != 4) {
    throw std::runtime_error("scene.json: " + what + " is not {position, quaternion}");
  }
  const Json& q = j["quaternion"];
  Quat quat(number(q[0], what), number(q[1], what), number(q[2], what), number(q[3], what));
  if (!(quat.norm() > 0.5)) throw std::runtime_error("scene.json: " + what + ".quaternion is not a rotation");
  Pose p;
  p.R = quat.normalized().toRotationMatrix();
  p.p = vec3(j["position"], what + ".position");
  return p;
}

ViewGeometry viewGeometry(const SystemConfig& system) {
  ViewGeometry g;
  g.config = system.controller;
  g.halfFieldOfView = sim::kHalfFieldOfView;
  g.scene = tools::cellGeometryJson(g.config, g.halfFieldOfView);
  return g;
}

ViewGeometry viewGeometry(const SystemConfig& system, const Json& s) {
  ViewGeometry g = viewGeometry(system);
  if (!s.is_object()) throw std::runtime_error("scene.json: not a JSON object");
  ControllerConfig& c = g.config;
  if (s.contains("camera_arm_base")) c.cameraArmBase = poseFromJson(s["camera_arm_base"], "camera_arm_base");
  if (s.contains("flange_to_gripper")) c.corrector.flangeToGripper = poseFromJson(s["flange_to_gripper"], "flange_to_gripper");
  if (s.contains("flange_to_camera")) c.cameraServo.flangeToCamera = poseFromJson(s["flange_to_camera"], "flange_to_camera");
  if (s.contains("camera_half_fov")) g.halfFieldOfView = number(s["camera_half_fov"], "camera_half_fov");
  if (s.contains("object_pose")) g.trueObject = poseFromJson(s["object_pose"], "object_pose");
  if (s.contains("shapes")) {
    if (!s["shapes"].is_array() || s["shapes"].size() > static_cast<std::size_t>(kMaxCollisionShapes)) {
      throw std::runtime_error("scene.json: shapes is not a list of at most " + std::to_string(kMaxCollisionShapes));
    }
    c.scene = CollisionScene{};
    for (std::size_t i = 0; i < s["shapes"].size(); ++i) {
      c.scene.add(shapeFromJson(s["shapes"][i], "shapes[" + std::to_string(i) + "]"));
    }
  }
  const Json limits = s.value("joint_limits", Json::object());
  const Json models = s.value("robot_models", Json::object());
  for (const char* arm : {"gripper_arm", "camera_arm"}) {
    std::optional<ViperModel>& model = std::string(arm) == "gripper_arm" ? c.gripperArm : c.cameraArm;
    const JointLimits l = limitsFromJson(limits.value(arm, Json()), model->limits(), std::string("joint_limits.") + arm);
    if (models.contains(arm)) {
      model.emplace(modelFromJson(models[arm], l, std::string("robot_models.") + arm));
    } else {
      ViperParameters p = model->parameters();
      p.limits = l;
      model.emplace(p);
    }
  }
  // The page draws what was posed: the same keys, from the config just assembled, plus the
  // run's own extra keys (events, control points) as isc-sim wrote them.
  g.scene = tools::cellGeometryJson(c, g.halfFieldOfView);
  if (const Json& band = limits.value("gripper_arm", Json()).value("band", Json()); band.is_array()) {
    g.scene["joint_limits"]["gripper_arm"]["band"] = band;
  }
  if (g.trueObject) g.scene["object_pose"] = tools::poseJson(*g.trueObject);
  for (const char* key : {"control_points", "events"}) {
    if (s.contains(key)) g.scene[key] = s[key];
  }
  return g;
}

}  // namespace isc::view
