#include "control/trajectory/initial_trajectory.hpp"

#include <array>
#include <cmath>
#include <span>

#include "control/math/so3.hpp"

namespace isc {

Pose preGraspPose(const Vec3& approachAxis, double approachDistance) noexcept {
  const Vec3 z = -approachAxis;
  // 1e-4 = sin²(0.57°): below it the projection of x_O is mostly rounding noise.
  Vec3 x = Vec3::UnitX() - z.x() * z;
  if (x.squaredNorm() < 1e-4) x = Vec3::UnitY() - z.y() * z;
  x.normalize();
  Pose T;
  T.R.col(0) = x;
  T.R.col(1) = z.cross(x);
  T.R.col(2) = z;
  T.p = approachDistance * approachAxis;
  return T;
}

Trajectory initialTrajectory(const Pose& start, const TrajectoryParameters& params) noexcept {
  const Pose goal = preGraspPose(params.approachAxis, params.approachDistance);
  const int count = params.controlPointCount;
  const ClampedUniformKnots knots(count);
  Quat q0(start.R);
  Quat q1(goal.R);
  q0.normalize();
  q1.normalize();
  const Vec3 turn = so3Log(q0.conjugate() * q1);  // the short way: log picks w >= 0
  std::array<Vec3, kMaxControlPoints> x;
  std::array<Quat, kMaxControlPoints> p;
  for (int i = 0; i < count; ++i) {
    const double t = (knots.knot(i + 1) + knots.knot(i + 2) + knots.knot(i + 3)) / 3.0;
    const auto k = static_cast<std::size_t>(i);
    x[k] = start.p + t * (goal.p - start.p);
    p[k] = q0 * so3Exp(t * turn);
  }
  const auto n = static_cast<std::size_t>(count);
  Trajectory trajectory(count);
  trajectory.setControlPoints(std::span<const Vec3>(x.data(), n), std::span<const Quat>(p.data(), n));
  return trajectory;
}

}  // namespace isc
