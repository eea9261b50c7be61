#include "control/trajectory/motion_directions.hpp"

namespace isc {

MotionDirectionMatrix motionDirections(const Vec3& x) noexcept {
  MotionDirectionMatrix Q = MotionDirectionMatrix::Zero();
  const double distance = x.norm();  // ‖P_s,i‖, P_s,i = 0 - x_i
  if (!(distance > 1e-6)) return Q;
  const double rate = 1.0 / distance;
  const Vec3 s = -x * rate;
  const Vec3 ey = Vec3::UnitY();
  const Vec3 ex = Vec3::UnitX();
  Q.block<3, 1>(0, 0) = rate * ey.cross(x);
  Q.block<3, 1>(3, 0) = rate * ey;
  Q.block<3, 1>(0, 1) = rate * ex.cross(x);
  Q.block<3, 1>(3, 1) = rate * ex;
  Q.block<3, 1>(3, 2) = rate * s;  // the rate of m_1, m_2 (not the printed 1 rad/s): see the header
  return Q;
}

ControlPointTwist operatorTwist(const Vec3& x, double gain, const Vec3& lambda) noexcept {
  const Vec6 twist = gain * (motionDirections(x) * lambda);
  return {twist.head<3>(), twist.tail<3>()};
}

}  // namespace isc
