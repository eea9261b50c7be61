#include "control/camera/camera_servo.hpp"

#include <Eigen/Cholesky>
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
  // Damped pseudo-inverse A^T (A A^T + mu^2 I)^-1: bounded joint rates near singular
  // configurations of the arm or of the features.
  const Eigen::Matrix3d AAt = A * A.transpose() + params.damping * params.damping * Eigen::Matrix3d::Identity();
  const Eigen::LDLT<Eigen::Matrix3d> solver(AAt);
  const Eigen::Matrix<double, 6, 3> Apinv = A.transpose() * solver.solve(Eigen::Matrix3d::Identity());
  const Mat6 nullSpace = Mat6::Identity() - Apinv * A;
  // The pull acts on the command, the quantity the soft limits clamp: the measured joints
  // trail it by the drives' lag, and a pull on them would let the command sit on the limit.
  JointVector qdot = Apinv * desiredRate + nullSpace * jointLimitPull(cameraArm.limits(), params, qCommand);

  // One uniform scale keeps the direction of the joint motion while respecting the rate limit.
  const double peak = qdot.cwiseAbs().maxCoeff();
  if (peak > params.maxJointSpeed) qdot *= params.maxJointSpeed / peak;
  if (!qdot.allFinite()) return out;

  out.qTarget = cameraArm.limits().clampSoft(qCommand + qdot * dt);
  out.qdot = (out.qTarget - qCommand) / dt;
  out.status = CameraServoStatus::kServoing;
  return out;
}

}  // namespace isc
