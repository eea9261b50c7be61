#include "control/trajectory/trajectory.hpp"

namespace isc {

bool Trajectory::setControlPoints(std::span<const Vec3> x, std::span<const Quat> p) noexcept {
  if (x.size() != p.size()) return false;
  QuaternionSpline orientation(orientation_);
  if (!orientation.setControlPoints(p)) return false;
  if (!position_.setControlPoints(x)) return false;
  orientation_ = orientation;
  return true;
}

void Trajectory::sample(double u, TrajectorySample& out) const noexcept {
  sample(u, basisValues(position_.knots(), u), out);
}

void Trajectory::sample(double u, const SplineBasis& basis, TrajectorySample& out) const noexcept {
  orientation_.evaluate(cumulativeBasis(basis), out.orientation, out.pose.R, out.orientationSensitivity);
  out.u = !(u > 0.0) ? 0.0 : (u < 1.0 ? u : 1.0);  // as basisValues clamps it, NaN included
  out.pose.p = position_.position(basis);
  out.span = basis.span;
  out.firstIndex = basis.firstIndex();
  out.positionWeight = basis.value;
}

Pose Trajectory::pose(double u) const noexcept {
  const SplineBasis basis = basisValues(position_.knots(), u);
  Pose T;
  T.R = orientation_.orientation(cumulativeBasis(basis)).toRotationMatrix();
  T.p = position_.position(basis);
  return T;
}

}  // namespace isc
