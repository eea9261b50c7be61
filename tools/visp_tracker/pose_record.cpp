#include "tools/visp_tracker/pose_record.hpp"

#include <cmath>

namespace isc::visp {
namespace {

/// Below this |w| a rotation is a half turn within rounding: sin(π) in a matrix is 1e-16,
/// so the sign of w there is noise and must not decide the record's sign.
constexpr double kHalfTurnW = 1e-12;

/// w > 0; for a half turn (|w| <= kHalfTurnW) the largest of x, y, z (the first of equals)
/// positive and w = |w|: q and -q are one rotation, so one of them is the record.
void canonicalSign(double q[4]) noexcept {
  bool flip = q[0] < 0.0;
  if (std::fabs(q[0]) <= kHalfTurnW) {
    int largest = 1;
    for (int i = 2; i < 4; ++i) {
      if (std::fabs(q[i]) > std::fabs(q[largest]) + 1e-9) largest = i;
    }
    flip = q[largest] < 0.0;
  }
  if (flip) {
    for (int i = 0; i < 4; ++i) q[i] = -q[i];
  }
  q[0] = std::fabs(q[0]);  // w >= 0 (a half turn's w moves by at most 1e-12: 2e-12 rad)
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
