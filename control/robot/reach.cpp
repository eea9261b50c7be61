#include "control/robot/reach.hpp"

#include <cmath>

namespace isc {

ReachProjection projectIntoReach(const ViperModel& model, const Pose& flange, double margin) noexcept {
  ReachProjection out;
  out.flange = flange;
  out.excess = projectIntoReach(model, out.flange, margin, out.inward);
  return out;
}

double projectIntoReach(const ViperModel& model, Pose& flange, double margin, Vec3& inward) noexcept {
  const Vec3 z = flange.R.col(2);
  const Vec3 pw = flange.p - model.flangeOffset() * z;
  const double rho = std::sqrt(pw.x() * pw.x() + pw.y() * pw.y());
  const double a1 = model.dh(0).a;
  const double outer = model.dh(1).a + model.forearmLength() - margin;
  const double inner = std::fabs(model.dh(1).a - model.forearmLength()) + margin;
  // Inside (the usual case) is decided on r² without a division: the shoulder point (joint
  // 2's axis, of the shoulder configuration facing the wrist centre) lies a1 along the
  // same radial direction as pw, so |pw − shoulder|² = (rho − a1)² + (z − d1)².
  const double dz = pw.z() - model.dh(0).d;
  const double r2 = (rho - a1) * (rho - a1) + dz * dz;
  if (r2 <= outer * outer && r2 >= inner * inner) return 0.0;
  const double inverseRho = 1.0 / rho;
  const Vec3 radial = rho > 1e-12 ? Vec3(pw.x() * inverseRho, pw.y() * inverseRho, 0.0) : Vec3::UnitX();
  const Vec3 shoulder = a1 * radial + Vec3(0.0, 0.0, model.dh(0).d);
  const Vec3 arm = pw - shoulder;
  const double r = arm.norm();  // from the vector itself: dir below is unit to rounding
  if (r <= outer && r >= inner) return 0.0;  // inside after all: r² rounded across the bound
  const Vec3 dir = r > 1e-12 ? Vec3(arm / r) : radial;
  const double target = r > outer ? outer : inner;
  inward = r > outer ? Vec3(-dir) : dir;
  const Vec3 pwNew = shoulder + target * dir;
  flange.p = pwNew + model.flangeOffset() * z;
  return r > outer ? r - outer : inner - r;
}

}  // namespace isc
