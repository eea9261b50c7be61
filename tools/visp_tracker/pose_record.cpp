#include "tools/visp_tracker/pose_record.hpp"

#include <cmath>

namespace isc::visp {
namespace {

/// w >= 0; at w == 0 the first non-zero of x, y, z positive: q and -q are one rotation.
void canonicalSign(double q[4]) noexcept {
  bool flip = q[0] < 0.0;
  if (q[0] == 0.0) {
    for (int i = 1; i < 4; ++i) {
      if (q[i] != 0.0) {
        flip = q[i] < 0.0;
        break;
      }
    }
  }
  if (flip) {
    for (int i = 0; i < 4; ++i) q[i] = -q[i];
  }
  q[0] = q[0] == 0.0 ? 0.0 : q[0];  // no -0 in the record: same rotation, same bytes
}

void normalise(double q[4]) noexcept {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; ++i) q[i] /= n;
}

}  // namespace

void quaternionFromRotation(const double R[3][3], double q[4]) noexcept {
  // Shepperd: 4 w² = 1 + tr, 4 x² = 1 + R00 - R11 - R22, …; start from the largest.
  const double tr = R[0][0] + R[1][1] + R[2][2];
  const double d[4] = {tr, R[0][0], R[1][1], R[2][2]};
  int k = 0;
  for (int i = 1; i < 4; ++i) {
    if (d[i] > d[k]) k = i;
  }
  if (k == 0) {
    const double s = 2.0 * std::sqrt(1.0 + tr);  // 4 w
    q[0] = 0.25 * s;
    q[1] = (R[2][1] - R[1][2]) / s;
    q[2] = (R[0][2] - R[2][0]) / s;
    q[3] = (R[1][0] - R[0][1]) / s;
  } else if (k == 1) {
    const double s = 2.0 * std::sqrt(1.0 + R[0][0] - R[1][1] - R[2][2]);  // 4 x
    q[0] = (R[2][1] - R[1][2]) / s;
    q[1] = 0.25 * s;
    q[2] = (R[0][1] + R[1][0]) / s;
    q[3] = (R[0][2] + R[2][0]) / s;
  } else if (k == 2) {
    const double s = 2.0 * std::sqrt(1.0 + R[1][1] - R[0][0] - R[2][2]);  // 4 y
    q[0] = (R[0][2] - R[2][0]) / s;
    q[1] = (R[0][1] + R[1][0]) / s;
    q[2] = 0.25 * s;
    q[3] = (R[1][2] + R[2][1]) / s;
  } else {
    const double s = 2.0 * std::sqrt(1.0 + R[2][2] - R[0][0] - R[1][1]);  // 4 z
    q[0] = (R[1][0] - R[0][1]) / s;
    q[1] = (R[0][2] + R[2][0]) / s;
    q[2] = (R[1][2] + R[2][1]) / s;
    q[3] = 0.25 * s;
  }
  canonicalQuaternion(q);
}

void canonicalQuaternion(double q[4]) noexcept {
  normalise(q);
  canonicalSign(q);
}

isc_vision_pose toRecord(const Pose& pose) noexcept {
  isc_vision_pose out{};
  double R[3][3];
  for (int i = 0; i < 3; ++i) {
    out.p[i] = pose.p[i];
    for (int j = 0; j < 3; ++j) R[i][j] = pose.R(i, j);
  }
  quaternionFromRotation(R, out.q);
  return out;
}

Pose toPose(const isc_vision_pose& pose) noexcept {
  Pose out;
  out.p = Vec3(pose.p[0], pose.p[1], pose.p[2]);
  out.R = Quat(pose.q[0], pose.q[1], pose.q[2], pose.q[3]).normalized().toRotationMatrix();
  return out;
}

}  // namespace isc::visp
