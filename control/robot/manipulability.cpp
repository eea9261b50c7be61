#include "control/robot/manipulability.hpp"

namespace isc {
namespace {

struct Factors {
  Vec3 z[6];   // joint axes
  Vec3 r[3];   // wrist centre minus joint origin, joints 1..3
  Vec3 a[3];   // columns of A: z_i x r_i
  Vec3 pw;     // wrist centre
  double detA = 0.0;
  double detB = 0.0;
};

Factors factor(const LinkFrames& frames) noexcept {
  Factors f;
  // Frames 4, 5 and 6 share their origin, the wrist centre.
  f.pw = frames.frame[3].p;
  for (int k = 0; k < 6; ++k) f.z[k] = frames.jointAxis(k);
  for (int i = 0; i < 3; ++i) {
    f.r[i] = f.pw - frames.jointOrigin(i);
    f.a[i] = f.z[i].cross(f.r[i]);
  }
  f.detA = f.a[0].dot(f.a[1].cross(f.a[2]));
  f.detB = f.z[3].dot(f.z[4].cross(f.z[5]));
  return f;
}

}  // namespace

double jacobianDeterminant(const LinkFrames& frames) noexcept {
  const Factors f = factor(frames);
  return f.detA * f.detB;
}

Manipulability manipulability(const LinkFrames& frames) noexcept {
  const Factors f = factor(frames);
  Manipulability m;
  m.det = f.detA * f.detB;
  m.w = std::abs(m.det);
  const double sign = m.det >= 0.0 ? 1.0 : -1.0;
  // A triple product is invariant under a rotation of all three vectors. Joint 1 turns
  // every a_i rigidly and joints 4–6 leave the wrist centre in place, so det A depends on
  // q2 and q3 only; joints 1–4 turn z4, z5, z6 rigidly (joint 4 about z4 itself) and
  // joint 6 spins z6 about itself, so det B depends on q5 only. Three derivatives remain.
  for (int k = 1; k < 3; ++k) {
    const Vec3& zk = f.z[k];
    Vec3 da[3];
    for (int i = 0; i < 3; ++i) {
      // k < i: a rigid rotation of a_i about joint k; k >= i: only the wrist centre moves.
      da[i] = k < i ? Vec3(zk.cross(f.a[i])) : Vec3(f.z[i].cross(zk.cross(f.r[k])));
    }
    const double dDetA = da[0].dot(f.a[1].cross(f.a[2])) + f.a[0].dot(da[1].cross(f.a[2])) +
                         f.a[0].dot(f.a[1].cross(da[2]));
    m.gradient[k] = sign * dDetA * f.detB;
  }
  // Joint 5 turns z6 only: d z6 / d q5 = z5 x z6.
  const double dDetB = f.z[3].dot(f.z[4].cross(f.z[4].cross(f.z[5])));
  m.gradient[4] = sign * f.detA * dDetB;
  return m;
}

Manipulability manipulability(const ViperModel& model, const JointVector& q) noexcept {
  LinkFrames frames;
  linkFrames(model, q, frames);
  return manipulability(frames);
}

}  // namespace isc
