#pragma once
// A tracker configuration built in code for the tests: the cell's 640x480 camera
// (config/vision/camera.xml), one object tag and two gripper tags.
#include <Eigen/Geometry>

#include "tools/visp_tracker/tracker_config.hpp"

namespace isc::visp::testing {

inline Pose poseOf(const Vec3& p, const Vec3& axisAngle) {
  Pose pose;
  pose.p = p;
  if (axisAngle.norm() > 0.0) pose.R = Eigen::AngleAxisd(axisAngle.norm(), axisAngle.normalized()).toRotationMatrix();
  return pose;
}

inline TrackerConfig testConfig() {
  TrackerConfig c;
  c.camera = CameraIntrinsics{};  // 640x480, px = py = 400, centre (319.5, 239.5)
  c.object.tags = {TagPlacement{0, 0.10, Pose::identity()}};
  // Two tags side by side on the gripper's back, 8 cm apart.
  c.gripper.tags = {TagPlacement{1, 0.05, poseOf(Vec3(-0.04, 0.0, 0.0), Vec3::Zero())},
                    TagPlacement{2, 0.05, poseOf(Vec3(0.04, 0.0, 0.0), Vec3::Zero())}};
  c.render.seed = 7;
  return c;
}

/// A body at `distance` (m) on the optical axis, its z axis tilted `tilt` (rad) away from
/// the camera about x, seen from the front (its tag faces the camera at tilt 0).
inline Pose facing(double distance, double tilt, const Vec3& offset = Vec3::Zero()) {
  // The tag's z (out of its face) towards the camera: a half turn about x, then the tilt.
  return poseOf(Vec3(0.0, 0.0, distance) + offset, Vec3::Zero()) *
         Pose{Eigen::AngleAxisd(M_PI + tilt, Vec3::UnitX()).toRotationMatrix(), Vec3::Zero()};
}

}  // namespace isc::visp::testing
