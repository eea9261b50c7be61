#include "control/camera/camera_servo.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace isc {

ParameterList<CameraServoParameters> CameraServoParameters::parameters() {
  using P = CameraServoParameters;
  static constexpr Parameter<P> kList[] = {
      {"gain_per_s", &P::gain, "1/s", Interval::closed(1e-3, 100.0), 1.0, "λ: decay rate of the image-feature error"},
      {"spread", &P::spread, "", Interval::closed(1e-3, 2.0), 1.0,
       "desired image distance of object and gripper (normalised image units)"},
      {"damping", &P::damping, "", Interval::closed(1e-6, 10.0), 1.0, "μ of the damped pseudo-inverse"},
      {"max_joint_speed_rad_s", &P::maxJointSpeed, "rad/s", Interval::closed(1e-3, 10.0), 1.0, "bound on every joint's speed"},
      {"joint_limit_gain_per_s", &P::jointLimitGain, "1/s", Interval::closed(0.0, 100.0), 1.0,
       "pull away from the soft limits, in the task's null space"},
      {"joint_limit_band_rad", &P::jointLimitBand, "rad", Interval::closed(1e-3, 3.0), 1.0,
       "the pull acts within this band of a soft limit"},
      {"min_depth_m", &P::minDepth, "m", Interval::closed(1e-3, 10.0), 1.0,
       "a point closer than this (or behind the camera) is not servoed on"},
      {"min_view_depth_m", &P::minViewDepth, "m", Interval::closed(0.0, 10.0), 1.0,
       "the camera backs away from a point nearer than this (so its markers fit the view), in the task's null space; 0: off"},
  };
  return kList;
}

std::string CameraServoParameters::validate() const {
  if (!flangeToCamera.R.allFinite() || !flangeToCamera.p.allFinite() ||
      !(flangeToCamera.R.transpose() * flangeToCamera.R).isApprox(Mat3::Identity(), 1e-9)) {
    return "flange_to_camera: must be a finite rigid transform";
  }
  return checkRanges(*this, parameters());
}

Mat6 cameraJacobian(const LinkFrames& frames, const Pose& flangeToCamera) noexcept {
  const Mat6 Jf = flangeJacobian(frames);
  const Pose camera = frames.flange() * flangeToCamera;
  const Mat3 Rt = camera.R.transpose();
  // The camera point moves as v_f + w x (p_c - p_f).
  const Mat3 lever = skew(camera.p - frames.flange().p);
  Mat6 J;
  J.topRows<3>() = Rt * (Jf.topRows<3>() - lever * Jf.bottomRows<3>());
  J.bottomRows<3>() = Rt * Jf.bottomRows<3>();
  return J;
}

namespace {

/// Joint rates (rad/s) that push each joint out of the band near its soft limits.
JointVector jointLimitPull(const JointLimits& limits, const CameraServoParameters& p, const JointVector& q) noexcept {
  JointVector pull = JointVector::Zero();
  for (int i = 0; i < 6; ++i) {
    const double lo = limits.lower[i] + limits.margin[i] + p.jointLimitBand;
    const double hi = limits.upper[i] - limits.margin[i] - p.jointLimitBand;
    if (q[i] < lo) pull[i] = p.jointLimitGain * (lo - q[i]);
    if (q[i] > hi) pull[i] = p.jointLimitGain * (hi - q[i]);
  }
  return pull;
}

/// Rate bounds (rad/s) of each joint from its soft limits: towards a limit at most
/// maxJointSpeed · d/band, d the distance left (a velocity damper: within `band` of the limit
/// a joint slows down continuously and, at 1 kHz, never reaches it), away from it anything.
/// Far from a limit the bound is beyond the speed cap, which the caller applies after.
void limitRateBounds(const JointLimits& limits, const CameraServoParameters& p, const JointVector& q,
                     JointVector& lo, JointVector& hi) noexcept {
  const double perRad = p.maxJointSpeed / p.jointLimitBand;
  for (int i = 0; i < 6; ++i) {
    lo[i] = -perRad * std::max(0.0, q[i] - (limits.lower[i] + limits.margin[i]));
    hi[i] = perRad * std::max(0.0, (limits.upper[i] - limits.margin[i]) - q[i]);
  }
}

/// d Z / d(camera twist) of a point fixed in the scene, seen at p (camera frame): the point
/// moves as -v - w x P in the camera frame, so dZ = -v_z - w_x Y + w_y X.
Eigen::Matrix<double, 1, 6> depthRow(const ImagePoint& p) noexcept {
  Eigen::Matrix<double, 1, 6> row;
  row << 0.0, 0.0, -1.0, -p.y * p.Z, p.x * p.Z, 0.0;
  return row;
}

/// Joint rates within `nullSpace` (the features' null space, held joints masked) that bring
/// each point nearer than minViewDepth back out towards it at `gain`: the damped least-norm
/// solution of (dZ/dq) N z = gain (Z_min - Z), both points at once when both are near (task
/// priority: the depth is reached through the motions that leave the features alone, e.g.
/// turning the view of the pair square on, not by backing straight off, which would shrink
/// the spread). Zero while both stand at least minViewDepth away, so it starts continuously.
JointVector viewDepthPush(const ImagePoint& object, const ImagePoint& gripper, const Mat6& Jc, const Mat6& nullSpace,
                          const CameraServoParameters& p) noexcept {
  Eigen::Matrix<double, 2, 6> rows = Eigen::Matrix<double, 2, 6>::Zero();
  Eigen::Vector2d rate = Eigen::Vector2d::Zero();
  int n = 0;
  for (const ImagePoint* point : {&object, &gripper}) {
    if (!(point->Z < p.minViewDepth)) continue;
    rows.row(n) = depthRow(*point) * Jc * nullSpace;
    rate[n] = p.gain * (p.minViewDepth - point->Z);
    ++n;
  }
  // Fixed sizes (no allocation in the loop): one row, or both.
  if (n == 0) return JointVector::Zero();
  const double mu2 = p.damping * p.damping;
  if (n == 1) {
    const Eigen::Matrix<double, 1, 6> b = rows.row(0);
    return nullSpace * (b.transpose() * (rate[0] / (b.squaredNorm() + mu2)));
  }
  const Eigen::Matrix2d BBt = rows * rows.transpose() + mu2 * Eigen::Matrix2d::Identity();
  return nullSpace * (rows.transpose() * BBt.ldlt().solve(rate));
}

}  // namespace

CameraServoOutput cameraServoStep(const ViperModel& cameraArm, const CameraServoParameters& params,
                                  const JointVector& q, const JointVector& qCommand, const Vec3& objectInCamera,
                                  const Vec3& gripperInCamera, const Vec3& gripperVelocityInCamera,
                                  double dt) noexcept {
  CameraServoOutput out;
  out.qTarget = qCommand;
  ImagePoint object, gripper;
  FeatureSet features;
  if (!q.allFinite() || !qCommand.allFinite() || !(dt > 0.0) || !gripperVelocityInCamera.allFinite() ||
      !projectPoint(objectInCamera, params.minDepth, object) ||
      !projectPoint(gripperInCamera, params.minDepth, gripper) || !computeFeatures(object, gripper, features)) {
    return out;  // hold still: no features to servo on
  }
  LinkFrames frames;
  linkFrames(cameraArm, q, frames);
  const Mat6 Jc = cameraJacobian(frames, params.flangeToCamera);

  out.error = features.s - Vec3(0.0, 0.0, params.spread);
  const Vec3 desiredRate = -params.gain * out.error - features.gripperMotion * gripperVelocityInCamera;
  const Mat36 A = features.L * Jc;
  // The pull acts on the command, the quantity the soft limits clamp: the measured joints
  // trail it by the drives' lag, and a pull on them would let the command sit on the limit.
  const JointVector pull = jointLimitPull(cameraArm.limits(), params, qCommand);
  JointVector lo, hi;
  limitRateBounds(cameraArm.limits(), params, qCommand, lo, hi);

  // Saturation in the null space (Flacco, De Luca, Khatib, ICRA 2012): a joint whose rate
  // would exceed its limit's bound is held at the bound and the task is solved again by the
  // others (at most six passes: each holds one more joint).
  // Clamping the result instead (as a plain clampSoft would) leaves the other joints moving
  // as if the clamped one still did its share: the features stop converging and the arm
  // drifts along the clamped joint's lost direction (issue #17: joint 5 pinned on its limit
  // while joint 6 spun the image).
  JointVector freeJoint = JointVector::Ones();
  JointVector saturatedRate = JointVector::Zero();
  JointVector qdot = JointVector::Zero();
  Mat6 nullSpace = Mat6::Identity();
  for (int pass = 0; pass <= 6; ++pass) {
    const Mat36 Afree = A * freeJoint.asDiagonal();
    // Damped pseudo-inverse A^T (A A^T + mu^2 I)^-1: bounded joint rates near singular
    // configurations of the arm or of the features.
    const Eigen::Matrix3d AAt =
        Afree * Afree.transpose() + params.damping * params.damping * Eigen::Matrix3d::Identity();
    const Eigen::LDLT<Eigen::Matrix3d> solver(AAt);
    const Eigen::Matrix<double, 6, 3> Apinv = Afree.transpose() * solver.solve(Eigen::Matrix3d::Identity());
    nullSpace = Mat6::Identity() - Apinv * Afree;
    // A held joint's rows of Apinv are zero and the pull is masked, so it keeps its rate.
    qdot = saturatedRate + Apinv * (desiredRate - A * saturatedRate) +
           nullSpace * freeJoint.cwiseProduct(pull);
    int worst = -1;
    double worstExcess = 0.0;
    for (int i = 0; i < 6; ++i) {
      const double excess = freeJoint[i] * std::max(qdot[i] - hi[i], lo[i] - qdot[i]);
      if (excess > worstExcess) {
        worst = i;
        worstExcess = excess;
      }
    }
    if (worst < 0) break;
    freeJoint[worst] = 0.0;
    saturatedRate[worst] = std::clamp(qdot[worst], lo[worst], hi[worst]);
    qdot[worst] = saturatedRate[worst];
  }
  qdot = qdot.cwiseMax(lo).cwiseMin(hi);  // the last pass's free joints, if six passes did not do

  // The view depth (header) in the null space of the features and of the held joints, with
  // what is left of the rate budget only: the largest share s in [0, 1] of it that keeps every
  // joint within the speed cap and its limit's bounds, so that it never slows the features'
  // task or the limits' avoidance down (none when they already use the whole budget).
  const JointVector backAway =
      viewDepthPush(object, gripper, Jc, Mat6(nullSpace * freeJoint.asDiagonal()), params);
  if (backAway.allFinite() && qdot.cwiseAbs().maxCoeff() <= params.maxJointSpeed) {
    double share = 1.0;
    for (int i = 0; i < 6; ++i) {
      const double top = std::min(hi[i], params.maxJointSpeed), bottom = std::max(lo[i], -params.maxJointSpeed);
      if (backAway[i] > 0.0) share = std::min(share, std::max(0.0, (top - qdot[i]) / backAway[i]));
      if (backAway[i] < 0.0) share = std::min(share, std::max(0.0, (bottom - qdot[i]) / backAway[i]));
    }
    qdot += share * backAway;
  }

  // One uniform scale keeps the direction of the joint motion while respecting the rate
  // limit; it keeps the limits' bounds too (each holds zero between its lo and hi).
  const double peak = qdot.cwiseAbs().maxCoeff();
  if (peak > params.maxJointSpeed) qdot *= params.maxJointSpeed / peak;
  if (!qdot.allFinite()) return out;

  out.qTarget = cameraArm.limits().clampSoft(qCommand + qdot * dt);
  out.qdot = (out.qTarget - qCommand) / dt;
  out.status = CameraServoStatus::kServoing;
  return out;
}

}  // namespace isc
