#include "drivers/sim/sim_cell.hpp"

#include <cmath>
#include <stdexcept>

#include "control/camera/image_features.hpp"
#include "control/math/so3.hpp"
#include "control/robot/viper_kinematics.hpp"

namespace isc::sim {
namespace {

SimJointDrivesParams driveParams(const SimCellParameters& p, double maxVelocity) {
  SimJointDrivesParams d;
  d.timeConstant = p.jointTimeConstant;
  d.maxVelocity = maxVelocity;
  return d;
}

SimCellParameters checked(SimCellParameters p) {
  if (!p.gripperArm || !p.cameraArm) throw std::invalid_argument("SimCell: both arm models are required");
  return p;
}

/// Half-angle of the simulated camera's field of view, as tan (normalised image units).
constexpr double kHalfFieldOfView = 0.6;  // about 62° across

}  // namespace

SimCell::SimCell(SimCellParameters parameters, const HandScript& hand)
    : p_(checked(std::move(parameters))),
      hand_(hand),
      gripper_(driveParams(p_, 2.0), p_.gripperQ0),
      camera_(driveParams(p_, 2.0), p_.cameraQ0),
      rng_(p_.seed),
      gripperQ_(p_.gripperQ0) {
  hal::HapticState s;
  s.status = hal::HapticLinkStatus::ok;
  s.buttons.deadman = hand_.deadman(0.0);
  haptic_.setState(s);
  delayed_.fill(s);
  nextCapture_ = 0.0;
  stepVision(SimFaults{});
}

Pose SimCell::gripperPose() const noexcept {
  return flangePose(*p_.gripperArm, gripperQ_) * p_.flangeToGripper;
}

void SimCell::stepDevice(const SimFaults& faults, double dt) noexcept {
  const double t = clock_.now();
  const MasterVector tau = faults.hapticLinkLoss ? MasterVector::Zero() : haptic_.lastCommand().force;
  const MasterVector target = hand_.target(t);
  const SimCellParameters& s = p_;
  // Eq. (13) with a diagonal inertia and viscous friction; the hand is a spring-damper
  // toward the operator's intended position. Semi-implicit Euler.
  const MasterVector handForce = (s.handStiffness.array() * (target - y_).array() - s.handDamping.array() * ydot_.array()).matrix();
  const MasterVector friction = -(s.deviceFriction.array() * ydot_.array()).matrix();
  const MasterVector accel = ((tau + handForce + friction).array() / s.deviceMass.array()).matrix();
  ydot_ += accel * dt;
  const MasterVector dy = ydot_ * dt;
  actuatorWork_ += tau.dot(dy);
  dissipated_ += (s.deviceFriction.array() * ydot_.array().square()).sum() * dt +
                 (s.handDamping.array() * ydot_.array().square()).sum() * dt;
  y_ += dy;

  hal::HapticState state;
  state.position = y_;
  state.velocity = ydot_;
  state.timestamp = t + dt;
  state.sequence = ++hapticSequence_;
  state.status = hal::HapticLinkStatus::ok;
  state.buttons.deadman = hand_.deadman(t + dt);
  const int lag = static_cast<int>(std::lround(faults.hapticDelay / dt));
  const int clampedLag = lag < 0 ? 0 : (lag >= kDelayRing ? kDelayRing - 1 : lag);
  // What the device driver would measure: the state answering a command comes back a tick
  // later, plus the injected delay.
  state.roundTripDelay = (clampedLag + 1) * dt;
  delayed_[static_cast<std::size_t>(delayHead_)] = state;
  hal::HapticState seen = delayed_[static_cast<std::size_t>((delayHead_ - clampedLag + kDelayRing) % kDelayRing)];
  delayHead_ = (delayHead_ + 1) % kDelayRing;
  if (faults.hapticLinkLoss) {
    seen = haptic_.state();  // nothing new arrives
    seen.status = hal::HapticLinkStatus::linkLost;
  }
  haptic_.setState(seen);
}

void SimCell::stepVision(const SimFaults& faults) noexcept {
  const double t = clock_.now();
  const SimCellParameters& s = p_;
  if (pending_ && t >= pendingRelease_) {
    if (!faults.visionDropout) vision_.publish(pendingSample_);
    pending_ = false;
  }
  if (t + 1e-12 < nextCapture_) return;
  nextCapture_ += 1.0 / s.visionRate;
  const Pose baseToCamera = p_.cameraArmBase * flangePose(*p_.cameraArm, joints(Arm::camera)) * p_.flangeToCamera;
  const Pose cameraToBase = baseToCamera.inverse();
  hal::VisionSample sample;
  sample.cTo = cameraToBase * s.baseToObject;
  sample.cTg = cameraToBase * gripperPose();
  if (s.visionNoise > 0.0) {
    std::normal_distribution<double> n(0.0, s.visionNoise);
    for (Pose* p : {&sample.cTo, &sample.cTg}) {
      p->p += Vec3(n(rng_), n(rng_), n(rng_));
      p->R = (so3Exp(Vec3(n(rng_), n(rng_), n(rng_))) * Quat(p->R)).normalized().toRotationMatrix();
    }
  }
  auto visible = [](const Vec3& point) {
    ImagePoint ip;
    return projectPoint(point, 0.05, ip) && std::fabs(ip.x) < kHalfFieldOfView && std::fabs(ip.y) < kHalfFieldOfView;
  };
  const bool objectSeen = visible(sample.cTo.p);
  const bool gripperSeen = visible(sample.cTg.p);
  lost_ = !objectSeen || !gripperSeen;
  sample.cToQuality = objectSeen ? hal::PoseQuality::ok : hal::PoseQuality::lost;
  sample.cTgQuality = gripperSeen ? hal::PoseQuality::ok : hal::PoseQuality::lost;
  sample.captureTime = t;
  sample.sequence = ++visionSequence_;
  pendingSample_ = sample;
  pendingRelease_ = t + s.visionLatency;
  pending_ = true;
}

void SimCell::setExternalJoints(Arm arm, const JointVector& q) noexcept {
  if (arm == Arm::gripper) {
    externalGripper_ = true;
    externalGripperQ_ = q;
  } else {
    externalCamera_ = true;
    externalCameraQ_ = q;
  }
}

JointVector SimCell::joints(Arm arm) const noexcept {
  if (arm == Arm::gripper) return externalGripper_ ? externalGripperQ_ : gripper_.position();
  return externalCamera_ ? externalCameraQ_ : camera_.position();
}

void SimCell::advance(const SimFaults& faults) noexcept {
  const double dt = p_.period;
  stepDevice(faults, dt);
  if (faults.driveFault && !driveFaultInjected_) {
    gripper_.injectFault(0);
    driveFaultInjected_ = true;
  }
  if (!faults.driveFault) driveFaultInjected_ = false;
  gripper_.step(dt);
  camera_.step(dt);
  gripperQ_ = joints(Arm::gripper);
  clock_.advance(dt);
  stepVision(faults);
}

}  // namespace isc::sim
