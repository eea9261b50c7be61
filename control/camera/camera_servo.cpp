#include "control/camera/camera_servo.hpp"

#include <Eigen/Cholesky>
#include <cmath>

namespace isc {

const char* CameraServoParameters::validate() const noexcept {
  if (!flangeToCamera.R.allFinite() || !flangeToCamera.p.allFinite() ||
      !(flangeToCamera.R.transpose() * flangeToCamera.R).isApprox(Mat3::Identity(), 1e-9)) {
    return "flange-to-camera transform must be a finite rotation and translation";
  }
  if (!(gain > 0.0 && gain < 100.0)) return "gain must be in (0, 100) 1/s";
  if (!(spread > 0.0 && spread < 2.0)) return "spread must be in (0, 2) (normalised image units)";
  if (!(damping > 0.0 && damping < 10.0)) return "damping must be in (0, 10)";
  if (!(maxJointSpeed > 0.0 && maxJointSpeed < 10.0)) return "maxJointSpeed must be in (0, 10) rad/s";
  if (!(jointLimitGain >= 0.0 && jointLimitGain < 100.0)) return "jointLimitGain must be in [0, 100) 1/s";
  if (!(jointLimitBand > 0.0 && jointLimitBand < 3.0)) return "jointLimitBand must be in (0, 3) rad";
  if (!(minDepth > 0.0 && minDepth < 10.0)) return "minDepth must be in (0, 10) m";
  return "";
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

}  // namespace

CameraServoOutput cameraServoStep(const ViperModel& cameraArm, const CameraServoParameters& params,
                                  const JointVector& q, const Vec3& objectInCamera, const Vec3& gripperInCamera,
                                  const Vec3& gripperVelocityInCamera, double dt) noexcept {
  CameraServoOutput out;
  out.qTarget = q;
  ImagePoint object, gripper;
  FeatureSet features;
  if (!q.allFinite() || !(dt > 0.0) || !gripperVelocityInCamera.allFinite() ||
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
  // Damped pseudo-inverse A^T (A A^T + mu^2 I)^-1: bounded joint rates near singular
  // configurations of the arm or of the features.
  const Eigen::Matrix3d AAt = A * A.transpose() + params.damping * params.damping * Eigen::Matrix3d::Identity();
  const Eigen::LDLT<Eigen::Matrix3d> solver(AAt);
  const Eigen::Matrix<double, 6, 3> Apinv = A.transpose() * solver.solve(Eigen::Matrix3d::Identity());
  const Mat6 nullSpace = Mat6::Identity() - Apinv * A;
  JointVector qdot = Apinv * desiredRate + nullSpace * jointLimitPull(cameraArm.limits(), params, q);

  // One uniform scale keeps the direction of the joint motion while respecting the rate limit.
  const double peak = qdot.cwiseAbs().maxCoeff();
  if (peak > params.maxJointSpeed) qdot *= params.maxJointSpeed / peak;
  if (!qdot.allFinite()) return out;

  out.qTarget = cameraArm.limits().clampSoft(q + qdot * dt);
  out.qdot = (out.qTarget - q) / dt;
  out.status = CameraServoStatus::kServoing;
  return out;
}

}  // namespace isc
