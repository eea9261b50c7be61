#pragma once
// Image features of the camera arm's visual servo (Sect. III-E; the notes' point
// features): the object origin and the gripper origin as normalised image points
// x = X/Z, y = Y/Z (no intrinsics needed: the tracker gives poses, not pixels).
#include <Eigen/Core>

#include "control/math/types.hpp"

namespace isc {

using Mat26 = Eigen::Matrix<double, 2, 6>;
using Mat36 = Eigen::Matrix<double, 3, 6>;

/// A point seen by the camera: normalised image coordinates and depth (m).
struct ImagePoint {
  double x = 0.0;
  double y = 0.0;
  double Z = 1.0;
};

/// Projection of a point given in the camera frame (m); false when it is not in
/// front of the camera (Z below `minDepth`).
bool projectPoint(const Vec3& pointInCamera, double minDepth, ImagePoint& out) noexcept;

/// Interaction matrix of a normalised point for the camera twist (v, w) in the camera
/// frame: xdot = L [v; w], with Lx = [-1/Z, 0, x/Z, xy, -(1+x^2), y] and
/// Ly = [0, -1/Z, y/Z, 1+y^2, -xy, -x].
Mat26 pointInteraction(const ImagePoint& p) noexcept;

/// How a point's own velocity (m/s, camera frame) moves its image: (1/Z)[1 0 -x; 0 1 -y].
Eigen::Matrix<double, 2, 3> pointMotionToImage(const ImagePoint& p) noexcept;

/// The servo's three features: the midpoint of object and gripper in the image (to be
/// centred) and their image distance (to be kept at a set spread, so both stay in
/// view and the camera neither zooms in on one nor loses the other).
struct FeatureSet {
  Vec3 s = Vec3::Zero();         ///< (x_mid, y_mid, spread)
  Mat36 L = Mat36::Zero();       ///< ds/d(camera twist)
  Mat26 Lobject = Mat26::Zero(); ///< the object point's own interaction matrix
  Mat26 Lgripper = Mat26::Zero();
  Eigen::Matrix<double, 3, 3> gripperMotion = Eigen::Matrix3d::Zero();  ///< ds/d(gripper point velocity)
};

/// False when the two points coincide in the image (spread direction undefined).
bool computeFeatures(const ImagePoint& object, const ImagePoint& gripper, FeatureSet& out) noexcept;

}  // namespace isc
