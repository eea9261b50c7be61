#include "tools/visp_tracker/visp_pose_conversion.hpp"

#include <visp3/core/vpRotationMatrix.h>

namespace isc::visp {

isc_vision_pose toRecord(const vpHomogeneousMatrix& M) {
  isc_vision_pose out{};
  double R[3][3];
  for (unsigned i = 0; i < 3; ++i) {
    out.p[i] = M[i][3];
    for (unsigned j = 0; j < 3; ++j) R[i][j] = M[i][j];
  }
  quaternionFromRotation(R, out.q);
  return out;
}

isc_vision_pose toRecord(const vpTranslationVector& t, const vpQuaternionVector& q) {
  isc_vision_pose out{};
  for (unsigned i = 0; i < 3; ++i) out.p[i] = t[i];
  // ViSP: x(), y(), z(), w() — stored in that order too; the record leads with w.
  out.q[0] = q.w();
  out.q[1] = q.x();
  out.q[2] = q.y();
  out.q[3] = q.z();
  canonicalQuaternion(out.q);
  return out;
}

vpQuaternionVector toQuaternionVector(const isc_vision_pose& pose) {
  return vpQuaternionVector(pose.q[1], pose.q[2], pose.q[3], pose.q[0]);  // x, y, z, w
}

vpHomogeneousMatrix toHomogeneousMatrix(const isc_vision_pose& pose) {
  return vpHomogeneousMatrix(vpTranslationVector(pose.p[0], pose.p[1], pose.p[2]), toQuaternionVector(pose));
}

vpHomogeneousMatrix toHomogeneousMatrix(const Pose& pose) {
  vpHomogeneousMatrix M;
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j) M[i][j] = pose.R(i, j);
    M[i][3] = pose.p[i];
  }
  return M;
}

Pose toPose(const vpHomogeneousMatrix& M) {
  Pose pose;
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j) pose.R(i, j) = M[i][j];
    pose.p[i] = M[i][3];
  }
  return pose;
}

}  // namespace isc::visp
