#include "control/robot/manipulability.hpp"

#include "control/robot/wrist_jacobian.hpp"

namespace isc {

double jacobianDeterminant(const LinkFrames& frames) noexcept {
  const WristCentreJacobian f = wristCentreJacobian(frames);
  return f.detA * f.detB;
}

Manipulability manipulability(const LinkFrames& frames) noexcept { return manipulability(wristCentreJacobian(frames)); }

Manipulability manipulability(const WristCentreJacobian& f) noexcept {
  Manipulability m;
  m.det = f.detA * f.detB;
  m.w = std::abs(m.det);
  const double sign = m.det >= 0.0 ? 1.0 : -1.0;
  // A triple product is invariant under a rotation of all three vectors. Joint 1 turns
  // every a_i rigidly and joints 4–6 leave the wrist centre in place, so det A depends on
  // q2 and q3 only; joints 1–4 turn z4, z5, z6 rigidly (joint 4 about z4 itself) and
  // joint 6 spins z6 about itself, so det B depends on q5 only. Three derivatives remain.
  for (int k = 1; k < 3; ++k) {
    const Vec3 zk = f.axis(k);
    Vec3 da[3];
    for (int i = 0; i < 3; ++i) {
      // k < i: a rigid rotation of a_i about joint k; k >= i: only the wrist centre moves.
      da[i] = k < i ? Vec3(zk.cross(f.A.col(i))) : Vec3(f.axis(i).cross(zk.cross(f.lever[static_cast<std::size_t>(k)])));
    }
    const double dDetA = da[0].dot(f.A.col(1).cross(f.A.col(2))) + f.A.col(0).dot(da[1].cross(f.A.col(2))) +
                         f.A.col(0).dot(f.A.col(1).cross(da[2]));
    m.gradient[k] = sign * dDetA * f.detB;
  }
  // Joint 5 turns z6 only: d z6 / d q5 = z5 x z6.
  const double dDetB = f.B.col(0).dot(f.B.col(1).cross(f.B.col(1).cross(f.B.col(2))));
  m.gradient[4] = sign * f.detA * dDetB;
  return m;
}

Manipulability manipulability(const ViperModel& model, const JointVector& q) noexcept {
  LinkFrames frames;
  linkFrames(model, q, frames);
  return manipulability(frames);
}

}  // namespace isc
