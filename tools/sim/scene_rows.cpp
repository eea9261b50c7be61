#include "tools/sim/scene_rows.hpp"

#include <cstdio>
#include <limits>

#include "control/camera/image_features.hpp"
#include "tools/common/cell_pose.hpp"

namespace isc::tools {

namespace {

void number(std::string& line, double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v == 0.0 ? 0.0 : v);  // -0 as 0: same run, same bytes
  if (!line.empty()) line += ',';
  line += b;
}

void point(std::string& line, const Vec3& p) {
  for (int i = 0; i < 3; ++i) number(line, p[i]);
}

void pose(std::string& line, const Pose& x) {
  point(line, x.p);
  Quat q(x.R);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  for (const double v : {q.w(), q.x(), q.y(), q.z()}) number(line, v);
}

void names(std::string& h, const std::string& prefix, const char* const* suffixes, int n) {
  for (int i = 0; i < n; ++i) h += "," + prefix + suffixes[i];
}

JointVector joints(const std::array<double, 6>& a) {
  JointVector q;
  for (int i = 0; i < 6; ++i) q[i] = a[static_cast<std::size_t>(i)];
  return q;
}

const char* const kXyz[] = {"_x", "_y", "_z"};
const char* const kPose[] = {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"};

}  // namespace

std::string sceneCsvHeader(int controlPoints, int shapes) {
  std::string h = "t,u";
  for (const char* arm : {"ga", "ca"}) {
    for (int i = 0; i < 9; ++i) names(h, std::string(arm) + "_" + std::to_string(i), kXyz, 3);
  }
  for (const char* frame : {"gripper", "camera", "object", "goal"}) names(h, frame, kPose, 7);
  for (int i = 1; i <= controlPoints; ++i) names(h, "cp_" + std::to_string(i), kXyz, 3);
  for (int k = 0; k <= kScenePathSegments; ++k) names(h, "path_" + std::to_string(k), kXyz, 3);
  h += ",proj_g_x,proj_g_y,proj_o_x,proj_o_y";
  for (int i = 0; i < shapes; ++i) names(h, "shape_" + std::to_string(i + 1), kPose, 7);
  return h;
}

std::string sceneCsvRow(const ControllerConfig& c, const TelemetryRecord& r, const Trajectory& trajectory,
                        const Pose& baseToObject, const Pose& trueObject) {
  const CellPose cell = cellPose(c, joints(r.q), joints(r.qc));
  std::string line;
  number(line, r.t);
  number(line, r.u);
  for (const ArmPoints* arm : {&cell.gripperArm, &cell.cameraArm}) {
    for (const Vec3& p : *arm) point(line, p);
  }
  pose(line, cell.gripper);
  pose(line, cell.camera);
  pose(line, baseToObject);
  pose(line, baseToObject * trajectory.pose(1.0));
  for (int i = 0; i < trajectory.controlPointCount(); ++i)
    point(line, baseToObject * trajectory.position().controlPoint(i));
  for (int k = 0; k <= kScenePathSegments; ++k) {
    point(line, (baseToObject * trajectory.pose(static_cast<double>(k) / kScenePathSegments)).p);
  }
  // Where the camera sees gripper and object (behind the camera: NaN, never a made-up point).
  const Pose cameraFromBase = cell.camera.inverse();
  for (const Vec3& p : {cell.gripper.p, trueObject.p}) {
    ImagePoint ip;
    const bool seen = projectPoint(cameraFromBase * p, 1e-3, ip);
    number(line, seen ? ip.x : std::numeric_limits<double>::quiet_NaN());
    number(line, seen ? ip.y : std::numeric_limits<double>::quiet_NaN());
  }
  for (int i = 0; i < c.scene.shape_count; ++i) pose(line, shapeWorldPose(c, c.scene.shapes[static_cast<std::size_t>(i)], cell));
  line += '\n';
  return line;
}

}  // namespace isc::tools
