#pragma once
// Fixed-size Eigen types shared by the control code. Everything here lives on
// the stack: the 1 kHz loop never allocates.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace isc {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;

/// Joint-space vector of a 6-axis arm (rad, rad/s, …).
using JointVector = Eigen::Matrix<double, 6, 1>;

/// Rigid transform a_T_b: maps coordinates in frame b to frame a (R: rotation, p: translation, m).
/// Kept as R and p rather than a 4x4 so composition costs 27+9 multiplications, not 64.
struct Pose {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();

  static Pose identity() noexcept { return {}; }

  Pose operator*(const Pose& b) const noexcept { return {R * b.R, R * b.p + p}; }
  Vec3 operator*(const Vec3& x) const noexcept { return R * x + p; }
  Pose inverse() const noexcept {
    const Mat3 Rt = R.transpose();
    return {Rt, -(Rt * p)};
  }
};

inline Mat3 skew(const Vec3& v) noexcept {
  Mat3 S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

}  // namespace isc
