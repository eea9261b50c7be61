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
  for (int k = 0; k < 6; ++k) {
    const Vec3& zk = f.z[k];
    // d a_i / d q_k: a rigid rotation of a_i about joint k when k precedes i;
    // otherwise only the wrist centre moves, by z_k x (pw - o_k) (zero for the wrist joints).
    Vec3 da[3];
    for (int i = 0; i < 3; ++i) {
      if (k < i) {
        da[i] = zk.cross(f.a[i]);
      } else if (k < 3) {
        da[i] = f.z[i].cross(zk.cross(f.r[k]));
      } else {
        da[i].setZero();
      }
    }
    const double dDetA = da[0].dot(f.a[1].cross(f.a[2])) + f.a[0].dot(da[1].cross(f.a[2])) +
                         f.a[0].dot(f.a[1].cross(da[2]));
    Vec3 dz[3];
    for (int j = 0; j < 3; ++j) {
      dz[j] = k < j + 3 ? Vec3(zk.cross(f.z[j + 3])) : Vec3::Zero();
    }
    const double dDetB = dz[0].dot(f.z[4].cross(f.z[5])) + f.z[3].dot(dz[1].cross(f.z[5])) +
                         f.z[3].dot(f.z[4].cross(dz[2]));
    m.gradient[k] = sign * (dDetA * f.detB + f.detA * dDetB);
  }
  return m;
}

Manipulability manipulability(const ViperModel& model, const JointVector& q) noexcept {
  LinkFrames frames;
  linkFrames(model, q, frames);
  return manipulability(frames);
}

}  // namespace isc
