#include "control/robot/viper_kinematics.hpp"

#include "control/math/fast_trig.hpp"

namespace isc {
namespace {

SinCos at(const JointTrig& t, int i) noexcept {
  return {t.s[static_cast<std::size_t>(i)], t.c[static_cast<std::size_t>(i)]};
}

// Standard DH step applied column-wise: R' = R Rz(theta) Rx(alpha), p' = p + R (a c, a s, d).
// alpha is a compile-time quarter turn (-1, 0, +1: the model checked the table is
// (-90, 0, -90, 90, -90, 0) deg), so Rx(alpha) is a column swap and a sign, not a
// multiplication on FK's critical path.
// `from` and `to` may be the same frame (the columns are read first).
template <int kAlphaQuarterTurns>
inline void dhStep(const DhRow& row, SinCos t, const Pose& from, Pose& to) noexcept {
  const Vec3 r0 = from.R.col(0);
  const Vec3 r1 = from.R.col(1);
  const Vec3 r2 = from.R.col(2);
  const Vec3 x = t.c * r0 + t.s * r1;
  const Vec3 u = t.c * r1 - t.s * r0;
  to.p = from.p + row.d * r2 + row.a * x;
  to.R.col(0) = x;
  if constexpr (kAlphaQuarterTurns == 0) {
    to.R.col(1) = u;
    to.R.col(2) = r2;
  } else if constexpr (kAlphaQuarterTurns == 1) {
    to.R.col(1) = r2;
    to.R.col(2) = -u;
  } else {
    to.R.col(1) = -r2;
    to.R.col(2) = u;
  }
}

/// Frame 1 from the base frame, written out: no product with the identity.
inline void firstFrame(const ViperModel& model, const JointTrig& t, Pose& T) noexcept {
  const DhRow& r1 = model.dh(0);
  const SinCos t1 = at(t, 0);
  T.R << t1.c, 0.0, -t1.s,  //
      t1.s, 0.0, t1.c,      //
      0.0, -1.0, 0.0;
  T.p << r1.a * t1.c, r1.a * t1.s, r1.d;
}

/// frame[k] from frame[k - 1], k = 1..5. With from = to it is the flange chain in one frame;
/// linkFrames writes each frame where it is kept instead of copying one frame there
/// (docs/timing.md, "Store forwarding").
template <typename FrameAt>
inline void chain(const ViperModel& model, const JointTrig& t, FrameAt&& frame) noexcept {
  firstFrame(model, t, frame(0));
  dhStep<0>(model.dh(1), at(t, 1), frame(0), frame(1));
  dhStep<-1>(model.dh(2), at(t, 2), frame(1), frame(2));
  dhStep<1>(model.dh(3), at(t, 3), frame(2), frame(3));
  dhStep<-1>(model.dh(4), at(t, 4), frame(3), frame(4));
  dhStep<0>(model.dh(5), at(t, 5), frame(4), frame(5));
}


}  // namespace

JointTrig jointTrig(const ViperModel& model, const JointVector& q) noexcept {
  double theta[6];
  for (int i = 0; i < 6; ++i) theta[i] = q[i] + model.dh(i).theta_offset;
  JointTrig t;
  fastSinCos<6>(theta, t.s.data(), t.c.data());
  return t;
}

Pose flangePose(const ViperModel& model, const JointVector& q) noexcept {
  Pose T;
  chain(model, jointTrig(model, q), [&](int) -> Pose& { return T; });
  T.p += model.flangeOffset() * T.R.col(2);
  return T;
}

void linkFrames(const ViperModel& model, const JointVector& q, LinkFrames& out) noexcept {
  linkFrames(model, jointTrig(model, q), out);
}

void linkFrames(const ViperModel& model, const JointTrig& trig, LinkFrames& out) noexcept {
  chain(model, trig, [&](int i) -> Pose& { return out.frame[static_cast<std::size_t>(i)]; });
  // The flange: frame 6 moved along its z, its columns written as dhStep writes them.
  const Pose& six = out.frame[5];
  Pose& flange = out.frame[6];
  flange.p = six.p + model.flangeOffset() * six.R.col(2);
  for (int c = 0; c < 3; ++c) flange.R.col(c) = six.R.col(c);
}

Mat6 flangeJacobian(const LinkFrames& frames) noexcept {
  Mat6 J;
  const Vec3 pe = frames.flange().p;
  for (int k = 0; k < 6; ++k) {
    const Vec3 z = frames.jointAxis(k);
    J.block<3, 1>(0, k) = z.cross(pe - frames.jointOrigin(k));
    J.block<3, 1>(3, k) = z;
  }
  return J;
}

Mat6 flangeJacobian(const ViperModel& model, const JointVector& q) noexcept {
  LinkFrames frames;
  linkFrames(model, q, frames);
  return flangeJacobian(frames);
}

Eigen::Matrix<double, 3, 6> pointJacobian(const LinkFrames& frames, int link, const Vec3& point) noexcept {
  Eigen::Matrix<double, 3, 6> J = Eigen::Matrix<double, 3, 6>::Zero();
  // The flange moves with joint 6; a point on link `link` moves with joints 1..link.
  const int moving = link > 6 ? 6 : link;
  for (int k = 0; k < moving; ++k) {
    J.col(k) = frames.jointAxis(k).cross(point - frames.jointOrigin(k));
  }
  return J;
}

}  // namespace isc
