#include "control/camera/image_features.hpp"

#include <cmath>

namespace isc {

bool projectPoint(const Vec3& pointInCamera, double minDepth, ImagePoint& out) noexcept {
  if (!pointInCamera.allFinite() || !(pointInCamera.z() >= minDepth)) return false;
  out.Z = pointInCamera.z();
  out.x = pointInCamera.x() / out.Z;
  out.y = pointInCamera.y() / out.Z;
  return true;
}

Mat26 pointInteraction(const ImagePoint& p) noexcept {
  const double iz = 1.0 / p.Z;
  Mat26 L;
  L << -iz, 0.0, p.x * iz, p.x * p.y, -(1.0 + p.x * p.x), p.y,  //
      0.0, -iz, p.y * iz, 1.0 + p.y * p.y, -p.x * p.y, -p.x;
  return L;
}

Eigen::Matrix<double, 2, 3> pointMotionToImage(const ImagePoint& p) noexcept {
  const double iz = 1.0 / p.Z;
  Eigen::Matrix<double, 2, 3> M;
  M << iz, 0.0, -p.x * iz, 0.0, iz, -p.y * iz;
  return M;
}

bool computeFeatures(const ImagePoint& object, const ImagePoint& gripper, FeatureSet& out) noexcept {
  const Eigen::Vector2d po(object.x, object.y);
  const Eigen::Vector2d pg(gripper.x, gripper.y);
  const Eigen::Vector2d delta = pg - po;
  const double spread = delta.norm();
  if (!(spread > 1e-9)) return false;
  const Eigen::Vector2d n = delta / spread;

  out.Lobject = pointInteraction(object);
  out.Lgripper = pointInteraction(gripper);
  out.s << 0.5 * (po + pg), spread;
  out.L.topRows<2>() = 0.5 * (out.Lobject + out.Lgripper);
  out.L.row(2) = n.transpose() * (out.Lgripper - out.Lobject);
  const Eigen::Matrix<double, 2, 3> G = pointMotionToImage(gripper);
  out.gripperMotion.topRows<2>() = 0.5 * G;
  out.gripperMotion.row(2) = n.transpose() * G;
  return true;
}

}  // namespace isc
