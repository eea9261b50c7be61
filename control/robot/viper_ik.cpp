#include "control/robot/viper_ik.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "control/math/fast_trig.hpp"
#include "control/math/simd.hpp"

namespace isc {
namespace {

constexpr double kPi = std::numbers::pi;

/// a into (-pi, pi] for |a| < 3 pi (atan2 plus offsets never exceed that); two
/// compares instead of std::remainder's libm call, 48 times per solve.
inline double wrapPi(double a) noexcept {
  if (a > kPi) a -= 2.0 * kPi;
  if (a > kPi) a -= 2.0 * kPi;
  if (a <= -kPi) a += 2.0 * kPi;
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

/// Wrapped, range-checked joint value: q_i = theta_i - offset_i, shifted by 2 pi into
/// the limits nearest the reference; false when no shift is within the limits.
inline bool jointValue(const ViperModel& model, const JointVector& reference, int i, double theta,
                       double& q) noexcept {
  q = wrapPi(theta - model.dh(i).theta_offset);
  return model.limits().wrapNearest(i, reference[i], q);
}

/// Collects every solution within limits.
struct CollectAll {
  const ViperModel& model;
  const JointVector& reference;
  IkSolutions& out;

  bool worthExploring(double /*lowerBound*/) const noexcept { return true; }
  void add(const std::array<double, 6>& theta) noexcept {
    JointVector q;
    for (int i = 0; i < 6; ++i) {
      if (!jointValue(model, reference, i, theta[static_cast<std::size_t>(i)], q[i])) return;
    }
    out.q[static_cast<std::size_t>(out.count++)] = q;
  }
};

/// Keeps only the solution nearest the reference, and skips branches whose first
/// joints alone are already farther than the best so far (exact branch and bound:
/// the squared distance only grows with more joints).
struct KeepNearest {
  const ViperModel& model;
  const JointVector& reference;
  JointVector best = JointVector::Zero();
  double bestDistance = std::numeric_limits<double>::infinity();
  bool found = false;

  bool worthExploring(double lowerBound) const noexcept { return lowerBound < bestDistance; }
  void add(const std::array<double, 6>& theta) noexcept {
    JointVector q;
    for (int i = 0; i < 6; ++i) {
      if (!jointValue(model, reference, i, theta[static_cast<std::size_t>(i)], q[i])) return;
    }
    const double d = (q - reference).squaredNorm();
    if (d < bestDistance) {
      best = q;
      bestDistance = d;
      found = true;
    }
  }
};

/// Squared distance of the first `n` joints from the reference, +inf when one of them
/// has no in-range value: a lower bound on the distance of any completion.
inline double partialDistance(const ViperModel& model, const JointVector& reference, const double* theta,
                              int n) noexcept {
  double d = 0.0;
  for (int i = 0; i < n; ++i) {
    double q = 0.0;
    if (!jointValue(model, reference, i, theta[i], q)) return std::numeric_limits<double>::infinity();
    d += (q - reference[i]) * (q - reference[i]);
  }
  return d;
}

/// The closed form, in stages that every solver goes through (T is double, or
/// simd::Double4 for four poses at once, which then take exactly the arithmetic of one
/// solved alone). With alpha = (-90°, 0, -90°), as ViperModel checks, every sine and cosine
/// follows algebraically from the wrist centre and the flange orientation: the angles
/// themselves are atan2 of the pairs, taken at the end.

/// The elbow triangle of a shoulder direction (c1, s1) = (cos θ1, sin θ1), both elbows: the
/// wrist centre pw in the (x1, y1) plane relative to frame 1's origin (X, Y at distance r),
/// and cos δ (δ = θ3 + β): beyond 1 + tol.elbow (unclamped) the wrist centre is out of this
/// shoulder's reach; clamped, with |sin δ|, the elbows' common part.
template <typename T>
struct ElbowTriangle {
  T X;
  T Y;
  T inverseR;
  T unclampedCosDelta;
  T cd;          ///< cos δ, clamped to [-1, 1]
  T sinDeltaAbs;  ///< |sin δ|
};

template <typename T>
[[gnu::always_inline]] inline ElbowTriangle<T> elbowTriangle(const ViperModel& model, T c1, T s1, T pwx, T pwy,
                                                             T pwz) noexcept {
  const double a2 = model.dh(1).a;
  const double L = model.forearmLength();
  // A reciprocal instead of a division on the chain from the wrist centre to the angles (it
  // is latency-bound); it does not depend on the pose at all.
  const double inverseTwoA2L = 1.0 / (2.0 * a2 * L);
  ElbowTriangle<T> t;
  t.X = c1 * pwx + s1 * pwy - model.dh(0).a;
  t.Y = model.sinAlpha(0) * (pwz - model.dh(0).d);
  const T r2 = t.X * t.X + t.Y * t.Y;
  t.unclampedCosDelta = (r2 - a2 * a2 - L * L) * inverseTwoA2L;
  const T& u = t.unclampedCosDelta;
  t.cd = u > 1.0 ? T{} + 1.0 : (u < -1.0 ? T{} - 1.0 : u);  // not fmin/fmax: libm calls
  t.sinDeltaAbs = simd::sqrtOf(1.0 - t.cd * t.cd);
  t.inverseR = 1.0 / simd::sqrtOf(r2);
  return t;
}

/// The arm of one elbow (sin δ of sign elbowSign): (cos, sin) of θ2, θ3 and φ = θ2 + θ3.
template <typename T>
struct ArmTrig {
  T sd;  ///< sin δ
  T c2;
  T s2;
  T c3;
  T s3;
  T cphi;
  T sphi;
};

template <typename T>
[[gnu::always_inline]] inline ArmTrig<T> armTrig(const ViperModel& model, const ElbowTriangle<T>& t,
                                                 double elbowSign) noexcept {
  const double a2 = model.dh(1).a;
  const double L = model.forearmLength();
  ArmTrig<T> a;
  a.sd = elbowSign * t.sinDeltaAbs;
  // θ2 = atan2(Y, X) − atan2(L sd, a2 + L cd); the second triangle has hypotenuse r.
  const T ca = t.X * t.inverseR, sa = t.Y * t.inverseR;
  const T cg = (a2 + L * t.cd) * t.inverseR, sg = L * a.sd * t.inverseR;
  a.c2 = ca * cg + sa * sg;
  a.s2 = sa * cg - ca * sg;
  // θ3 = δ − β; φ = θ2 + θ3.
  a.c3 = t.cd * model.cosForearmAngle() + a.sd * model.sinForearmAngle();
  a.s3 = a.sd * model.cosForearmAngle() - t.cd * model.sinForearmAngle();
  a.cphi = a.c2 * a.c3 - a.s2 * a.s3;
  a.sphi = a.s2 * a.c3 + a.c2 * a.s3;
  return a;
}

/// The wrist of one arm: the six entries of 3_R_6 = 0_R_3ᵀ R it needs (R column-major, as
/// Eigen stores it; the rows of 0_R_3ᵀ are (cφ c1, cφ s1, −sφ), (s1, −c1, 0),
/// (−sφ c1, −sφ s1, −cφ)), and the (cos, sin) pairs of θ4, θ5 and θ6 for the wrist whose
/// sin θ5 has wristSign. The flipped wrist (θ4 + π, −θ5, θ6 + π) is the same atan2 with
/// its sines and cosines negated. θ6 comes from 5_R_6 = (3_R_5)ᵀ 3_R_6 with θ4's pair, not
/// from row 2 of 3_R_6 alone: near the singularity both atan2 see tiny arguments, and only
/// this keeps their errors cancelling in θ4 + θ6.
template <typename T>
struct WristTrig {
  T M00;
  T M10;
  T M20;
  T M02;
  T M12;
  T M22;
  T s5abs;  ///< |sin θ5|: below tol.wrist the wrist is singular
  T c4;
  T s4;
  T c5;
  T s5;
  T c6;  ///< (5_R_6)(0, 0): θ6 = atan2(s6, c6)
  T s6;  ///< (5_R_6)(1, 0)
};

template <typename T>
[[gnu::always_inline]] inline WristTrig<T> wristTrig(const T* R, T c1, T s1, T cphi, T sphi, double wristSign) noexcept {
  const T u0 = cphi * c1, u1 = cphi * s1, w0 = sphi * c1, w1 = sphi * s1;
  const auto M0 = [&](int j) { return u0 * R[3 * j] + u1 * R[3 * j + 1] - sphi * R[3 * j + 2]; };
  const auto M1 = [&](int j) { return s1 * R[3 * j] - c1 * R[3 * j + 1]; };
  const auto M2 = [&](int j) { return -(w0 * R[3 * j]) - w1 * R[3 * j + 1] - cphi * R[3 * j + 2]; };
  WristTrig<T> w;
  w.M02 = M0(2);
  w.M12 = M1(2);
  w.M22 = M2(2);
  w.M00 = M0(0);
  w.M10 = M1(0);
  w.M20 = M2(0);
  w.s5abs = simd::sqrtOf(w.M02 * w.M02 + w.M12 * w.M12);
  const T inverseS5 = -wristSign / w.s5abs;
  w.c4 = w.M02 * inverseS5;
  w.s4 = w.M12 * inverseS5;
  w.c5 = w.M22;
  w.s5 = wristSign * w.s5abs;
  w.c6 = w.c4 * w.c5 * w.M00 + w.s4 * w.c5 * w.M10 + w.s5 * w.M20;
  w.s6 = -w.s4 * w.M00 + w.c4 * w.M10;
  return w;
}

/// Which branches to solve: bit 0/1 = shoulder facing / flipped, elbow +/- sin(delta),
/// wrist sin(theta5) >= 0 / < 0.
struct Branches {
  unsigned shoulder = 3;
  unsigned elbow = 3;
  unsigned wrist = 3;
};

/// Every branch, through the stages above; `sink` decides which branches to explore and
/// what to keep. On the shoulder and wrist singular sets, where branches meet, the
/// reference's q1 or q4 is kept. Returns false when the wrist centre is out of reach of
/// both shoulder configurations.
template <typename Sink>
bool solve(const ViperModel& model, const Pose& flange, const JointVector& reference, const IkTolerances& tol,
           Sink& sink, const Branches& branches = {}) noexcept {
  const Vec3 pw = flange.p - model.flangeOffset() * flange.R.col(2);
  const double rho = std::sqrt(pw.x() * pw.x() + pw.y() * pw.y());

  // Shoulder: the wrist centre must lie in the plane of joints 2 and 3.
  double theta1[2];
  double c1s[2];
  double s1s[2];
  if (rho < tol.shoulder) {
    theta1[0] = reference[0] + model.dh(0).theta_offset;
    const SinCos sc = fastSinCos(theta1[0]);
    c1s[0] = sc.c;
    s1s[0] = sc.s;
  } else {
    theta1[0] = fastAtan2(pw.y(), pw.x());
    c1s[0] = pw.x() / rho;
    s1s[0] = pw.y() / rho;
  }
  theta1[1] = theta1[0] + kPi;
  c1s[1] = -c1s[0];
  s1s[1] = -s1s[0];
  // Explore the shoulder nearer the reference first, so the other one is often pruned.
  const double bound1[2] = {partialDistance(model, reference, &theta1[0], 1),
                            partialDistance(model, reference, &theta1[1], 1)};
  const int order[2] = {bound1[1] < bound1[0] ? 1 : 0, bound1[1] < bound1[0] ? 0 : 1};

  bool reachable = false;
  for (const int shoulder : order) {
    const double c1 = c1s[shoulder];
    const double s1 = s1s[shoulder];
    const ElbowTriangle<double> triangle = elbowTriangle(model, c1, s1, pw.x(), pw.y(), pw.z());
    if (std::fabs(triangle.unclampedCosDelta) > 1.0 + tol.elbow) continue;
    reachable = true;
    if (!(branches.shoulder & (1u << shoulder)) || !sink.worthExploring(bound1[shoulder])) continue;
    const double delta = fastAtan2(triangle.sinDeltaAbs, triangle.cd);
    const int elbowCount = triangle.sinDeltaAbs == 0.0 ? 1 : 2;  // both elbows coincide at full stretch or fold
    for (int elbow = 0; elbow < elbowCount; ++elbow) {
      if (!(branches.elbow & (1u << elbow))) continue;
      const ArmTrig<double> arm = armTrig(model, triangle, elbow == 0 ? 1.0 : -1.0);
      const double angles[3] = {theta1[shoulder], fastAtan2(arm.s2, arm.c2),
                                (elbow == 0 ? delta : -delta) - model.forearmAngle()};
      if (!sink.worthExploring(partialDistance(model, reference, angles, 3))) continue;
      const WristTrig<double> w = wristTrig(flange.R.data(), c1, s1, arm.cphi, arm.sphi, 1.0);
      if (w.s5abs < tol.wrist) {
        // Wrist singular: only theta4 +/- theta6 is determined; keep the reference q4.
        const double theta4 = reference[3] + model.dh(3).theta_offset;
        const double theta5 = w.M22 > 0.0 ? 0.0 : kPi;
        const double theta6 = w.M22 > 0.0 ? fastAtan2(w.M10, w.M00) - theta4 : theta4 + fastAtan2(w.M10, -w.M00);
        sink.add({angles[0], angles[1], angles[2], theta4, theta5, theta6});
        continue;
      }
      const double wrist[3] = {fastAtan2(w.s4, w.c4), fastAtan2(w.s5, w.c5), fastAtan2(w.s6, w.c6)};
      if (branches.wrist & 1u) sink.add({angles[0], angles[1], angles[2], wrist[0], wrist[1], wrist[2]});
      if (branches.wrist & 2u) {
        sink.add({angles[0], angles[1], angles[2], wrist[0] + kPi, -wrist[1], wrist[2] + kPi});
      }
    }
  }
  return reachable;
}

/// One branch's sines and cosines: θ_i = atan2(y_i, x_i) (for i = 2 that is δ = θ3 + β)
/// and θ3's own (s3, c3). `ok` is false (per lane) where the branch has no solution or the
/// pose sits on a wrist or shoulder singular set.
template <typename T>
struct BranchTrig {
  std::array<T, 6> y;
  std::array<T, 6> x;
  T s3;
  T c3;
  decltype(T{} < T{}) ok;
};

/// One branch (shoulder, elbow and wrist flip chosen by sign), straight-line, through the
/// stages: the continued IK's path, from the flange orientation R (column-major) and the
/// wrist centre pw at distance rho from the joint-1 axis. One batch of atan2 ends it.
template <typename T>
[[gnu::always_inline]] inline void branchTrig(const ViperModel& model, const T* R, T pwx, T pwy, T pwz, T rho,
                                              double shoulderSign, double elbowSign, double wristSign,
                                              const IkTolerances& tol, BranchTrig<T>& out) noexcept {
  const T inverseRho = shoulderSign / rho;
  const T c1 = pwx * inverseRho;
  const T s1 = pwy * inverseRho;
  const ElbowTriangle<T> triangle = elbowTriangle(model, c1, s1, pwx, pwy, pwz);
  const auto reachable = simd::absOf(triangle.unclampedCosDelta) <= 1.0 + tol.elbow;
  const ArmTrig<T> arm = armTrig(model, triangle, elbowSign);
  const WristTrig<T> w = wristTrig(R, c1, s1, arm.cphi, arm.sphi, wristSign);
  out.y = {s1, arm.s2, arm.sd, w.s4, w.s5, w.s6};
  out.x = {c1, arm.c2, triangle.cd, w.c4, w.c5, w.c6};
  out.s3 = arm.s3;  // every pair is a unit vector already (M is a rotation), θ3 = δ − β included
  out.c3 = arm.c3;
  out.ok = (rho >= tol.shoulder) & reachable & (w.s5abs >= tol.wrist);
}

/// The joint values of a branch from its DH angles (theta[2] = δ), wrapped into the limits
/// nearest the reference, and the sines and cosines they have; false when a joint has no
/// value within its limits.
inline bool branchJoints(const ViperModel& model, const JointVector& reference, double (&theta)[6],
                         const std::array<double, 6>& y, const std::array<double, 6>& x, double s3, double c3,
                         JointVector& q, JointTrig& trig) noexcept {
  theta[2] -= model.forearmAngle();  // theta3 = delta - beta
  JointVector angle;
  for (int i = 0; i < 6; ++i) angle[i] = theta[i] - model.dh(i).theta_offset;
  if (!model.limits().wrapNearest(reference, angle)) return false;
  q = angle;
  trig.s = {y[0], y[1], s3, y[3], y[4], y[5]};
  trig.c = {x[0], x[1], c3, x[3], x[4], x[5]};
  return true;
}

/// Returns kOk with q, or kNoSolutionWithinLimits, or kUnreachable — also when the pose
/// sits on a wrist or shoulder singular set, where the branches meet and only the general
/// solve (which keeps the reference's q4 or q1) applies.
IkStatus solveBranch(const ViperModel& model, const Pose& flange, const Vec3& pw, double rho,
                     const JointVector& reference, const IkTolerances& tol, double shoulderSign, double elbowSign,
                     double wristSign, JointVector& q, JointTrig& trig) noexcept {
  BranchTrig<double> b;
  branchTrig<double>(model, flange.R.data(), pw.x(), pw.y(), pw.z(), rho, shoulderSign, elbowSign, wristSign, tol, b);
  if (!b.ok) return IkStatus::kUnreachable;
  double theta[6];
  fastAtan2<6>(b.y.data(), b.x.data(), theta);
  return branchJoints(model, reference, theta, b.y, b.x, b.s3, b.c3, q, trig) ? IkStatus::kOk
                                                                               : IkStatus::kNoSolutionWithinLimits;
}

}  // namespace

const char* toString(IkStatus status) noexcept {
  switch (status) {
    case IkStatus::kOk: return "ok";
    case IkStatus::kUnreachable: return "pose out of reach";
    case IkStatus::kNoSolutionWithinLimits: return "no solution within joint limits";
  }
  return "unknown";
}

IkStatus solveIkAll(const ViperModel& model, const Pose& flange, const JointVector& reference,
                    IkSolutions& out, const IkTolerances& tol) noexcept {
  out.count = 0;
  if (!flange.R.allFinite() || !flange.p.allFinite() || !reference.allFinite()) return IkStatus::kUnreachable;
  CollectAll sink{model, reference, out};
  if (!solve(model, flange, reference, tol, sink)) return IkStatus::kUnreachable;
  return out.count > 0 ? IkStatus::kOk : IkStatus::kNoSolutionWithinLimits;
}

IkStatus solveIkNearest(const ViperModel& model, const Pose& flange, const JointVector& reference,
                        JointVector& out, const IkTolerances& tol) noexcept {
  if (!flange.R.allFinite() || !flange.p.allFinite() || !reference.allFinite()) return IkStatus::kUnreachable;
  KeepNearest sink{model, reference};
  if (!solve(model, flange, reference, tol, sink)) return IkStatus::kUnreachable;
  if (!sink.found) return IkStatus::kNoSolutionWithinLimits;
  out = sink.best;
  return IkStatus::kOk;
}

namespace {

/// The general solve, for the paths of continueBranch that need it; its sines and cosines
/// are not at hand there, so they are evaluated from the answer.
IkStatus nearestWithTrig(const ViperModel& model, const Pose& flange, const JointVector& seed, JointVector& out,
                         JointTrig& trig, const IkTolerances& tol) noexcept {
  const IkStatus status = solveIkNearest(model, flange, seed, out, tol);
  if (status == IkStatus::kOk) trig = jointTrig(model, out);
  return status;
}

/// Within this (sine of the branch angle, or m from the joint-1 axis) of a singular set a
/// seed's branch is not trusted: branches meet there, and every one is searched.
constexpr double kNearSingular = 0.1;

/// What tells the seed's branch: sin(delta) (elbow), sin(theta5) (wrist) and the direction
/// theta1 points in (shoulder).
struct SeedBranch {
  double sinDelta;
  double sinTheta5;
  double cosTheta1;
  double sinTheta1;
};

SeedBranch seedBranch(const ViperModel& model, const JointVector& seed) noexcept {
  const double angles[3] = {seed[2] + model.dh(2).theta_offset + model.forearmAngle(),
                            seed[4] + model.dh(4).theta_offset, seed[0] + model.dh(0).theta_offset};
  double sines[3];
  double cosines[3];
  fastSinCos<3>(angles, sines, cosines);
  return {sines[0], sines[1], cosines[2], sines[2]};
}

SeedBranch seedBranch(const ViperModel& model, const JointTrig& t) noexcept {
  // delta = theta3 + beta
  const double sinDelta = t.s[2] * model.cosForearmAngle() + t.c[2] * model.sinForearmAngle();
  return {sinDelta, t.s[4], t.c[0], t.s[0]};
}

/// The shoulder, elbow and wrist a branch is told by (±1 each, as solveBranch takes them).
struct BranchSigns {
  double shoulder;
  double elbow;
  double wrist;
  bool operator==(const BranchSigns&) const = default;
};

/// The branch `seed` tells for a pose whose wrist centre is (pwx, pwy, ·) at rho from the
/// joint-1 axis: the signs of sin(delta) and sin(theta5), and the shoulder with theta1
/// within 90° of facing the wrist centre or turned by pi. False when the seed or the pose
/// is within kNearSingular of a singular set, where branches meet and every one is searched.
bool toldBranch(const SeedBranch& seed, double pwx, double pwy, double rho, BranchSigns& out) noexcept {
  if (std::fabs(seed.sinDelta) < kNearSingular || std::fabs(seed.sinTheta5) < kNearSingular || rho < kNearSingular) {
    return false;
  }
  out.shoulder = seed.cosTheta1 * pwx + seed.sinTheta1 * pwy > 0.0 ? 1.0 : -1.0;
  out.elbow = seed.sinDelta >= 0.0 ? 1.0 : -1.0;
  out.wrist = seed.sinTheta5 >= 0.0 ? 1.0 : -1.0;
  return true;
}

/// The seed's branch; `searched` tells whether the answer already comes from the full
/// search (near a singular set, or this shoulder out of reach), so that no caller repeats it.
IkStatus continueBranch(const ViperModel& model, const Pose& flange, const JointVector& seed,
                        const SeedBranch& branch, JointVector& out, JointTrig& trig, const IkTolerances& tol,
                        bool& searched) noexcept {
  searched = false;
  if (!flange.R.allFinite() || !flange.p.allFinite() || !seed.allFinite()) return IkStatus::kUnreachable;
  const Vec3 pw = flange.p - model.flangeOffset() * flange.R.col(2);
  const double rho = std::sqrt(pw.x() * pw.x() + pw.y() * pw.y());
  BranchSigns signs;
  if (!toldBranch(branch, pw.x(), pw.y(), rho, signs)) {
    searched = true;
    return nearestWithTrig(model, flange, seed, out, trig, tol);
  }
  JointVector q;
  const IkStatus status =
      solveBranch(model, flange, pw, rho, seed, tol, signs.shoulder, signs.elbow, signs.wrist, q, trig);
  if (status == IkStatus::kOk) {
    out = q;
    return status;
  }
  if (status == IkStatus::kUnreachable) {
    // Out of this shoulder's reach, or on a singular set: the other branches decide.
    searched = true;
    return nearestWithTrig(model, flange, seed, out, trig, tol);
  }
  return status;
}

}  // namespace

IkStatus solveIkOnBranch(const ViperModel& model, const Pose& flange, const JointVector& seed, JointVector& out,
                         const IkTolerances& tol) noexcept {
  JointTrig trig;
  return solveIkOnBranch(model, flange, seed, out, trig, tol);
}

IkStatus solveIkOnBranch(const ViperModel& model, const Pose& flange, const JointVector& seed, JointVector& out,
                         JointTrig& trig, const IkTolerances& tol) noexcept {
  bool searched = false;
  return continueBranch(model, flange, seed, seedBranch(model, seed), out, trig, tol, searched);
}

IkStatus solveIkOnBranch(const ViperModel& model, const Pose& flange, const JointVector& seed,
                         const JointTrig& seedTrig, JointVector& out, JointTrig& trig,
                         const IkTolerances& tol) noexcept {
  bool searched = false;
  return continueBranch(model, flange, seed, seedBranch(model, seedTrig), out, trig, tol, searched);
}

int solveIkOnBranchChain(const ViperModel& model, std::span<const Pose> flanges, const JointVector& seed,
                         const JointTrig& seedTrig, std::span<JointVector> out, std::span<JointTrig> trig,
                         const IkTolerances& tol) noexcept {
  const auto count = static_cast<int>(std::min({flanges.size(), out.size(), trig.size(), std::size_t{kIkChainLength}}));
  if (count == 0 || !seed.allFinite()) return 0;
  // The branch every pose is solved on: the seed's, told as continueBranch tells it for
  // the first pose. Whether each later pose's predecessor tells the same is checked below.
  const SeedBranch first = seedBranch(model, seedTrig);
  const double off = model.flangeOffset();
  // Per pose (lane k of each row): wrist centre, rho, the branch's sines and cosines and
  // its six atan2. Rows of lanes, so that SIMD results are stored whole; no initialisers:
  // every lane read below is written first.
  using Lanes = std::array<double, kIkChainLength>;
  std::array<Lanes, 3> pw;
  Lanes rho;
  std::array<Lanes, 6> y;
  std::array<Lanes, 6> x;
  std::array<Lanes, 6> theta;
  Lanes s3;
  Lanes c3;
  std::array<bool, kIkChainLength> ok;
  const auto wristCentre = [&](const Pose& f, int i) { return f.p[i] - off * f.R(i, 2); };
  const double pwx0 = wristCentre(flanges[0], 0);
  const double pwy0 = wristCentre(flanges[0], 1);
  BranchSigns chainSigns;
  if (!toldBranch(first, pwx0, pwy0, std::sqrt(pwx0 * pwx0 + pwy0 * pwy0), chainSigns)) return 0;  // the first is searched
  const double shoulderSign = chainSigns.shoulder, elbowSign = chainSigns.elbow, wristSign = chainSigns.wrist;
  using simd::Double4;
  const auto store = [](Lanes& to, Double4 v) { std::memcpy(to.data(), &v, sizeof v); };
  // Lanes past `count` repeat the first pose: finite, and never read. Each vector is built
  // from its four scalars at once (docs/timing.md, "Store forwarding").
  const Pose* lane[kIkChainLength];
  for (int k = 0; k < kIkChainLength; ++k) lane[k] = &flanges[static_cast<std::size_t>(k < count ? k : 0)];
  std::array<Double4, 9> R;
  std::array<Double4, 3> p;
  for (std::size_t e = 0; e < 9; ++e) {
    R[e] = Double4{lane[0]->R.data()[e], lane[1]->R.data()[e], lane[2]->R.data()[e], lane[3]->R.data()[e]};
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const auto I = static_cast<Eigen::Index>(i);
    p[i] = Double4{lane[0]->p[I], lane[1]->p[I], lane[2]->p[I], lane[3]->p[I]};
  }
  const Double4 px = p[0] - off * R[6];
  const Double4 py = p[1] - off * R[7];
  const Double4 pz = p[2] - off * R[8];
  const Double4 r = simd::sqrtOf(px * px + py * py);
  BranchTrig<Double4> b;
  branchTrig<Double4>(model, R.data(), px, py, pz, r, shoulderSign, elbowSign, wristSign, tol, b);
  store(pw[0], px);
  store(pw[1], py);
  store(pw[2], pz);
  store(rho, r);
  for (std::size_t i = 0; i < 6; ++i) {
    store(y[i], b.y[i]);
    store(x[i], b.x[i]);
    store(theta[i], detail::atan2Kernel(b.y[i], b.x[i]));
  }
  store(s3, b.s3);
  store(c3, b.c3);
  for (int k = 0; k < count; ++k) ok[static_cast<std::size_t>(k)] = b.ok[k] != 0;
  // In path order, the checks continueBranch makes with each pose's own seed (the pose
  // before it): the first pose that fails one is left to the caller's one-by-one solve.
  for (int k = 0; k < count; ++k) {
    const auto K = static_cast<std::size_t>(k);
    const Pose& f = flanges[K];
    if (!f.R.allFinite() || !f.p.allFinite()) return k;
    BranchSigns signs;
    if (!toldBranch(k == 0 ? first : seedBranch(model, trig[K - 1]), pw[0][K], pw[1][K], rho[K], signs) ||
        !(signs == chainSigns) || !ok[K]) {
      return k;
    }
    double angles[6];
    std::array<double, 6> ys;
    std::array<double, 6> xs;
    for (std::size_t i = 0; i < 6; ++i) {
      angles[i] = theta[i][K];
      ys[i] = y[i][K];
      xs[i] = x[i][K];
    }
    if (!branchJoints(model, k == 0 ? seed : out[K - 1], angles, ys, xs, s3[K], c3[K], out[K], trig[K])) return k;
  }
  return count;
}

IkStatus solveIkContinued(const ViperModel& model, const Pose& flange, const JointVector& seed, JointVector& out,
                          const IkTolerances& tol) noexcept {
  bool searched = false;
  JointTrig trig;
  const IkStatus status = continueBranch(model, flange, seed, seedBranch(model, seed), out, trig, tol, searched);
  // The seed's branch leaves the limits: another branch may still be within them.
  if (status == IkStatus::kNoSolutionWithinLimits && !searched) return solveIkNearest(model, flange, seed, out, tol);
  return status;
}

}  // namespace isc
