#include "drivers/sim/sim_cell.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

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
  if (!(p.visionRate > 0.0) || !(p.visionLatency >= 0.0) || p.visionLatency * p.visionRate >= kVisionInFlight - 1) {
    throw std::invalid_argument("SimCell: vision latency x rate must be below " + std::to_string(kVisionInFlight - 1) +
                                " frames in flight");
  }
  return p;
}

}  // namespace

SimCell::SimCell(SimCellParameters parameters, const HandScript& hand)
    : p_(checked(std::move(parameters))),
      hand_(hand),
      gripper_(driveParams(p_, 2.0), p_.gripperQ0),
      camera_(driveParams(p_, 2.0), p_.cameraQ0),
      rng_(p_.seed),
      gripperQ_(p_.gripperQ0),
      deviceCoupling_(p_.coupling, p_.period, p_.pspm) {
  hal::HapticState s;
  s.status = hal::HapticLinkStatus::kOk;
  s.buttons.deadman = hand_.deadman(0.0);
  haptic_.setState(s);
  nextCapture_ = 0.0;
  stepVision(SimFaults{});
}

Pose SimCell::gripperPose() const noexcept {
  return flangePose(*p_.gripperArm, gripperQ_) * p_.flangeToGripper;
}

double SimCell::linkDraw() noexcept {
  return static_cast<double>(linkRng_() >> 11) * 0x1.0p-53;  // the same bits on every platform
}

void SimCell::sendCommand(const SimFaults& faults, double t) noexcept {
  CommandDatagram& d = down_[downSent_ % kLinkRing];
  ++downSent_;
  d.command = haptic_.lastCommand();
  d.sent = t;
  d.lost = faults.hapticLinkLoss || (faults.hapticLoss > 0.0 && linkDraw() < faults.hapticLoss);
  const double jitter = faults.hapticJitter > 0.0 ? faults.hapticJitter * linkDraw() : 0.0;
  d.arrival = t + faults.hapticDelayDown + jitter;
  if (d.lost) ++downDropped_;
}

void SimCell::receiveCommand(double t) noexcept {
  // The newest datagram that has arrived is taken; older ones still in flight are stale.
  for (std::uint64_t i = downSent_; i > downAccepted_ && downSent_ - i < kLinkRing; --i) {
    const CommandDatagram& d = down_[(i - 1) % kLinkRing];
    if (d.lost || d.arrival > t + 1e-12) continue;
    deviceCommand_ = d.command;
    deviceCommandSent_ = d.sent;
    deviceCommandAccepted_ = t;
    downAccepted_ = i;
    return;
  }
}

void SimCell::sendState(const SimFaults& faults, const hal::HapticState& state, double t) noexcept {
  StateDatagram& d = up_[upSent_ % kLinkRing];
  ++upSent_;
  d.state = state;
  d.echo = deviceCommandSent_;
  d.lost = faults.hapticLinkLoss || (faults.hapticLoss > 0.0 && linkDraw() < faults.hapticLoss);
  const double jitter = faults.hapticJitter > 0.0 ? faults.hapticJitter * linkDraw() : 0.0;
  d.arrival = t + faults.hapticDelayUp + jitter;
  if (d.lost) ++upDropped_;
}

void SimCell::receiveState(double t) noexcept {
  for (std::uint64_t i = upSent_; i > upAccepted_ && upSent_ - i < kLinkRing; --i) {
    const StateDatagram& d = up_[(i - 1) % kLinkRing];
    if (d.lost || d.arrival > t + 1e-12) continue;
    hal::HapticState seen = d.state;
    seen.timestamp = t;
    upAccepted_ = i;
    stateAccepted_ = t;
    if (d.echo >= 0.0) {
      // What the driver measures: now − the echoed send time of our command (the simulated
      // device answers within its period, counted in the round trip).
      roundTrips_[static_cast<std::size_t>(roundTripHead_)] = t - d.echo;
      roundTripHead_ = (roundTripHead_ + 1) % kRoundTripWindow;
      if (roundTripCount_ < kRoundTripWindow) ++roundTripCount_;
      double m = roundTrips_[0];
      for (int k = 1; k < roundTripCount_; ++k) m = roundTrips_[static_cast<std::size_t>(k)] > m ? roundTrips_[static_cast<std::size_t>(k)] : m;
      roundTripMax_ = m;
    }
    seen.roundTripDelay = roundTripMax_;
    haptic_.setState(seen);
    return;
  }
}

void SimCell::stepDevice(const SimFaults& faults, double dt) noexcept {
  const double t = clock_.now();
  if (faults.hapticLinkSeed != linkSeed_) {
    linkSeed_ = faults.hapticLinkSeed;
    linkRng_.seed(linkSeed_);
  }
  // PC → device: this tick's command leaves now; the device takes the newest that arrived.
  sendCommand(faults, t);
  receiveCommand(t);
  const bool fresh = deviceCommandAccepted_ >= 0.0 && t - deviceCommandAccepted_ <= p_.linkTimeout + 1e-12 &&
                     !faults.hapticLinkLoss;
  sample_.y = y_;
  sample_.commandFresh = fresh;
  MasterVector tau = MasterVector::Zero();
  if (p_.couplingAtDevice) {
    // The coupling on the device's own sample y_k, from the newest set-point received; the
    // device's deadman and its command watchdog switch it off locally.
    const bool enabled = DeviceCoupling::enabledAtDevice(fresh, deviceCommand_.forcesEnabled, hand_.deadman(t));
    tau = deviceCoupling_.step(y_, deviceCommand_.setPoint, enabled);
    sample_.psiBar = deviceCoupling_.psiBar();
    sample_.reservoir = deviceCoupling_.reservoir();
  } else if (fresh) {
    tau = deviceCommand_.force;  // zero unless forces were enabled (SimHapticDevice::write)
  }
  sample_.tau = tau;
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
  sample_.work = actuatorWork_;
  dissipated_ += (s.deviceFriction.array() * ydot_.array().square()).sum() * dt +
                 (s.handDamping.array() * ydot_.array().square()).sum() * dt;
  y_ += dy;

  // Device → PC: the state at the end of the period; the PC side takes the newest arrived.
  hal::HapticState state;
  state.position = y_;
  state.velocity = ydot_;
  state.timestamp = t + dt;
  state.sequence = ++hapticSequence_;
  state.status = hal::HapticLinkStatus::kOk;
  state.buttons.deadman = hand_.deadman(t + dt);
  sendState(faults, state, t + dt);
  receiveState(t + dt);
  if (faults.hapticLinkLoss || t + dt - stateAccepted_ > p_.linkTimeout + 1e-12) {
    haptic_.state().status = hal::HapticLinkStatus::kLinkLost;  // nothing new arrives
  }
}

void SimCell::stepVision(const SimFaults& faults) noexcept {
  const double t = clock_.now();
  const SimCellParameters& s = p_;
  while (inFlightReleased_ < inFlightCaptured_) {
    const InFlightSample& oldest = inFlight_[inFlightReleased_ % kVisionInFlight];
    if (t < oldest.release) break;
    if (!faults.visionDropout) vision_.publish(oldest.sample);
    ++inFlightReleased_;
  }
  if (t + 1e-12 < nextCapture_) return;
  nextCapture_ += 1.0 / s.visionRate;
  const Pose baseToCamera = p_.cameraArmBase * flangePose(*p_.cameraArm, joints(Arm::kCamera)) * p_.flangeToCamera;
  const Pose cameraToBase = baseToCamera.inverse();
  hal::VisionSample sample;
  sample.cTo = cameraToBase * s.baseToObject;
  sample.cTg = cameraToBase * gripperPose();
  sample.captureTime = t;
  sample.sequence = ++visionSequence_;
  if (tracker_ != nullptr) {
    const hal::VisionSample measured = tracker_->measure(sample);
    sample.cTo = measured.cTo;
    sample.cTg = measured.cTg;
    sample.cToQuality = measured.cToQuality;
    sample.cTgQuality = measured.cTgQuality;
    lost_ = sample.cToQuality == hal::PoseQuality::kLost || sample.cTgQuality == hal::PoseQuality::kLost;
  } else {
    if (s.visionPositionNoise > 0.0 || s.visionAngleNoise > 0.0) {
      // Six draws per body in a fixed order: a run is reproducible from its seed.
      std::normal_distribution<double> n(0.0, 1.0);
      for (Pose* p : {&sample.cTo, &sample.cTg}) {
        const Vec3 dp(n(rng_), n(rng_), n(rng_));
        const Vec3 da(n(rng_), n(rng_), n(rng_));
        p->p += s.visionPositionNoise * dp;
        p->R = (so3Exp(s.visionAngleNoise * da) * Quat(p->R)).normalized().toRotationMatrix();
      }
    }
    auto visible = [](const Vec3& point) {
      ImagePoint ip;
      return projectPoint(point, 0.05, ip) && std::fabs(ip.x) < kHalfFieldOfView && std::fabs(ip.y) < kHalfFieldOfView;
    };
    const bool objectSeen = visible(sample.cTo.p);
    const bool gripperSeen = visible(sample.cTg.p);
    lost_ = !objectSeen || !gripperSeen;
    sample.cToQuality = objectSeen ? hal::PoseQuality::kOk : hal::PoseQuality::kLost;
    sample.cTgQuality = gripperSeen ? hal::PoseQuality::kOk : hal::PoseQuality::kLost;
  }
  // checked() keeps latency x rate below the capacity; were it full, the oldest would go.
  if (inFlightCaptured_ - inFlightReleased_ == kVisionInFlight) ++inFlightReleased_;
  inFlight_[inFlightCaptured_ % kVisionInFlight] = InFlightSample{sample, t + s.visionLatency};
  ++inFlightCaptured_;
}

void SimCell::setExternalJoints(Arm arm, const JointVector& q) noexcept {
  if (arm == Arm::kGripper) {
    externalGripper_ = true;
    externalGripperQ_ = q;
  } else {
    externalCamera_ = true;
    externalCameraQ_ = q;
  }
}

JointVector SimCell::joints(Arm arm) const noexcept {
  if (arm == Arm::kGripper) return externalGripper_ ? externalGripperQ_ : gripper_.position();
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
  gripperQ_ = joints(Arm::kGripper);
  clock_.advance(dt);
  stepVision(faults);
}

}  // namespace isc::sim
