#include "tools/view/frame_pose.hpp"

#include <cmath>
#include <optional>
#include <string>

#include "control/camera/image_features.hpp"
#include "control/trajectory/motion_directions.hpp"
#include "tools/common/cell_pose.hpp"

namespace isc::view {

namespace {

JointVector joints(const RunTable& t, std::size_t row, const std::string& prefix, bool& complete) {
  JointVector q = JointVector::Zero();
  for (int i = 0; i < 6; ++i) {
    const int c = t.column(prefix + std::to_string(i + 1));
    if (c < 0) {
      complete = false;
      continue;
    }
    q[i] = t.at(row, c);
  }
  return q;
}

Json jointsJson(const JointVector& q) {
  Json a = Json::array();
  for (int i = 0; i < 6; ++i) a.push_back(q[i]);
  return a;
}

Json pointsJson(const tools::ArmPoints& points) {
  Json a = Json::array();
  for (const Vec3& p : points) a.push_back(tools::pointJson(p));
  return a;
}

/// oT_g from the grip_* columns; nothing before the first object estimate (the placeholder
/// 0, 0, 0, 1, 0, 0, 0 of docs/telemetry.md) or when the run has no such columns.
std::optional<Pose> commandedGrip(const RunTable& t, std::size_t row) {
  if (!t.has("grip_qw")) return std::nullopt;
  const Vec3 p(t.value(row, "grip_x"), t.value(row, "grip_y"), t.value(row, "grip_z"));
  const Quat q(t.value(row, "grip_qw"), t.value(row, "grip_qx"), t.value(row, "grip_qy"), t.value(row, "grip_qz"));
  if (p.norm() == 0.0 || !(q.norm() > 0.5) || !p.allFinite()) return std::nullopt;
  return Pose{q.normalized().toRotationMatrix(), p};
}

Json imagePoint(const Pose& cameraFromBase, const Vec3& point) {
  ImagePoint ip;
  if (!projectPoint(cameraFromBase * point, 1e-3, ip)) return nullptr;
  return Json::array({ip.x, ip.y});
}

Json nullable(const RunTable& t, std::size_t row, const char* name) {
  const double v = t.value(row, name, std::nan(""));
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Json plannedTrajectory(const RunTable& plan, double t) {
  if (plan.empty()) return nullptr;
  const std::size_t r = plan.nearest(t);
  Json cps = Json::array(), path = Json::array();
  for (int i = 1;; ++i) {
    const int c = plan.column("cp_" + std::to_string(i) + "_x");
    if (c < 0) break;
    cps.push_back(Json::array({plan.at(r, c), plan.at(r, c + 1), plan.at(r, c + 2)}));
  }
  for (int k = 0;; ++k) {
    const int c = plan.column("path_" + std::to_string(k) + "_x");
    if (c < 0) break;
    path.push_back(Json::array({plan.at(r, c), plan.at(r, c + 1), plan.at(r, c + 2)}));
  }
  Json goal = nullptr;
  if (const int c = plan.column("goal_x"); c >= 0) {
    goal = Json{{"position", Json::array({plan.at(r, c), plan.at(r, c + 1), plan.at(r, c + 2)})},
                {"quaternion", Json::array({plan.at(r, c + 3), plan.at(r, c + 4), plan.at(r, c + 5), plan.at(r, c + 6)})}};
  }
  return Json{{"t", plan.at(r, 0)}, {"u", plan.value(r, "u")}, {"control_points", std::move(cps)},
              {"path", std::move(path)}, {"goal", std::move(goal)}};
}

}  // namespace

Json framePose(const ViewGeometry& g, const RunTable& rows, std::size_t row, const RunTable& plan) {
  bool complete = true;
  const JointVector q = joints(rows, row, "q_", complete);
  const JointVector qc = joints(rows, row, "qc_", complete);
  bool commandComplete = true;
  const JointVector qcmd = joints(rows, row, "qcmd_", commandComplete);
  const tools::CellPose cell = tools::cellPose(g.config, q, qc);
  Json j;
  j["t"] = rows.at(row, 0);
  j["row"] = row;
  j["u"] = rows.value(row, "u");
  j["q"] = jointsJson(q);
  j["qc"] = jointsJson(qc);
  j["joints_complete"] = complete;
  j["gripper_arm"] = pointsJson(cell.gripperArm);
  j["camera_arm"] = pointsJson(cell.cameraArm);
  j["gripper"] = tools::poseJson(cell.gripper);
  j["camera"] = tools::poseJson(cell.camera);
  Json shapes = Json::array();
  for (int i = 0; i < g.config.scene.shape_count; ++i) {
    shapes.push_back(tools::poseJson(tools::shapeWorldPose(g.config, g.config.scene.shapes[static_cast<std::size_t>(i)], cell)));
  }
  j["shapes"] = std::move(shapes);

  // The object: the simulated truth when the run says it, else what the firmware estimated,
  // recovered from the row: the commanded joints reach bT_o · oT_g, so bT_o = FK(qcmd) fT_g oT_g⁻¹.
  const std::optional<Pose> grip = commandedGrip(rows, row);
  std::optional<Pose> object = g.trueObject;
  const char* objectSource = "scene";
  if (!object && grip && commandComplete) {
    object = flangePose(*g.config.gripperArm, qcmd) * g.config.corrector.flangeToGripper * grip->inverse();
    objectSource = "estimate";
  }
  j["object"] = object ? tools::poseJson(*object) : Json(nullptr);
  j["object_source"] = object ? objectSource : "none";

  // The cue f (eq. 16) drawn where it acts: f_1, f_2 push the goal like λ_1, λ_2 do, rigid
  // turns about the object's y and x axes (motion_directions.hpp), so at the gripper they are
  // the linear part of m_1 f_1 + m_2 f_2; f_3 turns about the line of sight, drawn along it.
  const Vec3 f(rows.value(row, "f_1"), rows.value(row, "f_2"), rows.value(row, "f_3"));
  Json cue = Json{{"origin", tools::pointJson(cell.gripper.p)}, {"f", tools::pointJson(f)}};
  if (object && grip) {
    const MotionDirectionMatrix Q = motionDirections(grip->p);
    const Vec3 push = Q.block<3, 1>(0, 0) * f.x() + Q.block<3, 1>(0, 1) * f.y();
    const Vec3 pushDir = push.norm() > 0.0 ? Vec3(push.normalized()) : Vec3::Zero();
    const double pushN = std::hypot(f.x(), f.y());
    cue["push"] = tools::pointJson(object->R * pushDir * (pushN * kCueArrowMetresPerNewton));
    const Vec3 sight = (object->p - cell.gripper.p).normalized();
    cue["roll"] = tools::pointJson(sight * (f.z() * kCueArrowMetresPerNewton));
  } else {
    cue["push"] = nullptr;
    cue["roll"] = nullptr;
  }
  j["cue"] = std::move(cue);

  // The image plane: the tracker's own features when the telemetry has them (img_*), else the
  // gripper and object projected from the poses above (a picture of geometry, not a measurement).
  Json image;
  if (rows.has("img_g_x")) {
    image["source"] = "telemetry";
    image["gripper"] = Json::array({nullable(rows, row, "img_g_x"), nullable(rows, row, "img_g_y")});
    image["object"] = Json::array({nullable(rows, row, "img_o_x"), nullable(rows, row, "img_o_y")});
    image["midpoint"] = Json::array({nullable(rows, row, "img_mid_x"), nullable(rows, row, "img_mid_y")});
    image["spread"] = nullable(rows, row, "img_spread");
  } else {
    const Pose cameraFromBase = cell.camera.inverse();
    image["source"] = "projection";
    image["gripper"] = imagePoint(cameraFromBase, cell.gripper.p);
    image["object"] = object ? imagePoint(cameraFromBase, object->p) : Json(nullptr);
  }
  image["half_fov"] = g.halfFieldOfView;
  j["image"] = std::move(image);
  j["trajectory"] = plannedTrajectory(plan, rows.at(row, 0));
  return j;
}

}  // namespace isc::view
