#pragma once
// A Viper S850 work cell for the cost tests and the benchmark: four shapes on the
// gripper arm (upper arm, forearm, gripper body, fingers), the table, and the camera
// arm's forearm; 12 collision pairs after start-up exclusion.
#include <cmath>
#include <numbers>

#include "control/costs/collision_cost.hpp"
#include "control/costs/cost_sum.hpp"

namespace isc::test {

inline Pose rotZ(double a, const Vec3& p = Vec3::Zero()) {
  Pose T;
  T.R = Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
  T.p = p;
  return T;
}

inline CollisionScene workCell() {
  CollisionScene s;
  using O = ShapeOwner;
  // DH frame 2 has the upper arm along −x2 (a2 = 0.365 m); frame 3 the forearm along +z3
  // to the wrist centre (d4 = 0.405 m).
  s.add(CollisionShape::capsule(O::kGripperArm, 2, Vec3(-0.33, 0.0, 0.0), Vec3(-0.03, 0.0, 0.0), 0.06));
  s.add(CollisionShape::capsule(O::kGripperArm, 3, Vec3(0.0, 0.0, 0.06), Vec3(0.0, 0.0, 0.30), 0.05));
  Pose body;
  body.p = Vec3(0.0, 0.0, 0.05);
  s.add(CollisionShape::box(O::kGripperArm, 7, body, Vec3(0.04, 0.03, 0.05)));
  const Vec3 fingers[8] = {{-0.03, -0.01, 0.10}, {0.03, -0.01, 0.10}, {0.03, 0.01, 0.10}, {-0.03, 0.01, 0.10},
                           {-0.015, -0.005, 0.16}, {0.015, -0.005, 0.16}, {0.015, 0.005, 0.16}, {-0.015, 0.005, 0.16}};
  s.add(CollisionShape::hull(O::kGripperArm, 7, Pose{}, fingers, 8));
  Pose table;
  table.p = Vec3(0.65, 0.0, -0.03);
  s.add(CollisionShape::box(O::kWorld, 0, table, Vec3(0.35, 0.6, 0.03)));
  s.add(CollisionShape::capsule(O::kCameraArm, 3, Vec3(0.0, 0.0, 0.06), Vec3(0.0, 0.0, 0.30), 0.05));
  return s;
}

inline CostParameters workCellParameters() {
  CostParameters p;
  p.joint_limits.k_JL = 1.0;
  p.joint_limits.q_th.setConstant(0.3);
  p.singularity.k_S = 1e-6;
  p.singularity.epsilon = 0.01;
  p.singularity.w_min = 1e-4;
  p.collision.k_C = 100.0;
  p.collision.d_safe = 0.15;
  // Camera arm 1.1 m in front of the gripper arm, facing it.
  p.collision.base_T_camera_base = rotZ(std::numbers::pi, Vec3(1.1, 0.0, 0.0));
  return p;
}

}  // namespace isc::test
