#include "tests/support/corrector_fixture.hpp"

#include <vector>

#include "control/math/so3.hpp"
#include "tests/support/test_data.hpp"

namespace isc::test {

CorrectorCell::CorrectorCell() : arm(viper850()) {
  baseToObject.p = Vec3(0.55, 0.05, 0.10);
  q0 << 0.0, -1.2, 2.6, 0.0, 1.2, 0.0;
  trajectoryParams.controlPointCount = 10;
  trajectoryParams.operatorGains = TrajectoryParameters::linearGains(10);
  trajectoryParams.approachDistance = 0.15;
  costParams.joint_limits.k_JL = 10.0;
  costParams.joint_limits.q_th = JointVector::Constant(0.3);
  costParams.singularity.k_S = 1e-6;
  costParams.singularity.epsilon = 0.005;
  costParams.singularity.w_min = 1e-4;
  costParams.collision.d_safe = 0.05;
  costParams.collision.k_C = 100.0;
  costParams.collision.base_T_camera_base.p = Vec3(0.0, 5.0, 0.0);  // out of the way
  correctorParams.samples = 64;
  correctorParams.samplesPerTick = 64;
  correctorParams.gain = 1.0;
  correctorParams.flangeToGripper.p = Vec3(0.0, 0.0, 0.10);
  linkFrames(arm, q0, cameraFrames);
}

Pose CorrectorCell::startInObject() const {
  return baseToObject.inverse() * flangePose(arm, q0) * correctorParams.flangeToGripper;
}

Trajectory CorrectorCell::initial() const { return initialTrajectory(startInObject(), trajectoryParams); }

std::unique_ptr<ConstraintCost> CorrectorCell::cost() const {
  return std::make_unique<ConstraintCost>(arm.limits(), scene, costParams);
}

std::unique_ptr<Corrector> CorrectorCell::corrector() const {
  return std::make_unique<Corrector>(arm, *cost(), correctorParams);
}

void applyCorrection(Trajectory& t, const ControlPointTwists& twist, double eps) {
  for (int i = 0; i < t.controlPointCount(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    t.setPosition(i, t.position().controlPoint(i) + eps * twist[k].linear);
    t.setOrientation(i, (so3Exp(eps * twist[k].angular) * t.orientation().controlPoint(i)).normalized());
  }
}

Trajectory randomlyReshaped(const Trajectory& t, int firstMovable, double reach, double turn, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Trajectory out = t;
  for (int i = firstMovable; i < t.controlPointCount(); ++i) {
    const Vec3 dx(u(rng), u(rng), u(rng));
    const Vec3 dth(u(rng), u(rng), u(rng));
    out.setPosition(i, t.position().controlPoint(i) + reach * dx);
    out.setOrientation(i, (so3Exp(turn * dth) * t.orientation().controlPoint(i)).normalized());
  }
  return out;
}

}  // namespace isc::test
