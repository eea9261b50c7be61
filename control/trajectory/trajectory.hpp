#pragma once
// The planned gripper approach: position γ(x, u) (eq. 1) and orientation η(p, u) (eq. 2) on one
// knot vector, u in [0, 1] (0: start, 1: pre-grasp pose).
//
// FRAME: both curves live in the OBJECT frame F_O: sample().pose is oT_g(u), the gripper pose
// relative to the object, and the control points x_i (m), p_i and every derivative are expressed
// in F_O. The task is to approach the object, so the plan must move with it; the caller converts
// once to the arm base, IK target = bT_o · oT_g(u) (notes, "Frames").
#include <array>
#include <span>

#include "control/math/types.hpp"
#include "control/trajectory/position_spline.hpp"
#include "control/trajectory/quaternion_spline.hpp"

namespace isc {

/// One evaluation of the trajectory at u, with what the autonomous corrector needs from it
/// (eq. 10-12): the local weights of every active control point.
struct TrajectorySample {
  double u = 0.0;
  Pose pose;                            ///< oT_g(u): R = R(η(u)), p = γ(u) (m), object frame
  Quat orientation = Quat::Identity();  ///< η(u), unit, same rotation as pose.R
  int span = kSplineDegree;             ///< j, u_j <= u < u_{j+1} (j = n at u = 1)
  int firstIndex = 0;                   ///< j - 3: active control points are firstIndex + k, k = 0..3
  /// B_{j-3+k}(u): ∂γ/∂x_{j-3+k} = B_{j-3+k}(u) I₃ (dimensionless).
  std::array<double, kActivePoints> positionWeight{};
  /// ∂η/∂δθ_{j-3+k} (world/object frame, left perturbations; see quaternion_spline.hpp).
  OrientationSensitivity orientationSensitivity;
};

class Trajectory {
 public:
  /// n + 1 control points, all at the origin with identity orientation.
  explicit Trajectory(int controlPointCount = kMinControlPoints) noexcept
      : position_(controlPointCount), orientation_(controlPointCount) {}

  /// Replaces both control polygons; false (nothing changed) unless both have the same count in
  /// [kMinControlPoints, kMaxControlPoints] and every quaternion is finite and non-zero.
  bool setControlPoints(std::span<const Vec3> x, std::span<const Quat> p) noexcept;

  /// Fills every field of out at u (clamped to [0, 1]). Constant time, no allocation.
  void sample(double u, TrajectorySample& out) const noexcept;
  /// The same with the basis at u given (basisValues(position().knots(), u), which it must
  /// be): a caller sampling the same u again and again (the corrector's fixed grid)
  /// tabulates it once per control-point count.
  void sample(double u, const SplineBasis& basis, TrajectorySample& out) const noexcept;
  /// oT_g(u) only.
  Pose pose(double u) const noexcept;
  /// Span j of u: control points i > j do not act on the pose at u (Sect. III-B).
  int span(double u) const noexcept { return position_.knots().findSpan(u); }

  int controlPointCount() const noexcept { return position_.controlPointCount(); }
  const PositionSpline& position() const noexcept { return position_; }
  const QuaternionSpline& orientation() const noexcept { return orientation_; }
  /// Edits of single control points (the TrajectoryEditor's path): x_i (m), p_i (see
  /// QuaternionSpline::setControlPoint for the sign handling).
  void setPosition(int i, const Vec3& x) noexcept { position_.setControlPoint(i, x); }
  bool setOrientation(int i, const Quat& q) noexcept { return orientation_.setControlPoint(i, q); }

 private:
  PositionSpline position_;
  QuaternionSpline orientation_;
};

}  // namespace isc
