#include "firmware/controller/joint_command.hpp"

#include <cmath>

namespace isc {
namespace {

/// The wished velocity, after the acceleration then the velocity limit, applied for one tick.
void limitAndMove(JointCommandState& s, const JointVector& wanted, const CommandLimits& limits,
                  const JointLimits& joints, double dt) noexcept {
  const JointVector dvMax = limits.maxAcceleration * dt;
  JointVector v = wanted.cwiseMax(s.qdot - dvMax).cwiseMin(s.qdot + dvMax);
  v = v.cwiseMax(-limits.maxVelocity).cwiseMin(limits.maxVelocity);
  const JointVector next = joints.clampSoft(s.q + v * dt);
  s.qdot = (next - s.q) / dt;
  s.q = next;
}

}  // namespace

void stepJointCommand(JointCommandState& s, const JointVector& target, const CommandLimits& limits,
                      const JointLimits& joints, double dt) noexcept {
  // The target's own velocity, bounded: an IK that changes branch is a jump, not a motion.
  JointVector feedforward = JointVector::Zero();
  if (s.haveTarget) {
    feedforward = ((target - s.target) / dt).cwiseMax(-limits.maxVelocity).cwiseMin(limits.maxVelocity);
  }
  s.target = target;
  s.haveTarget = true;
  JointVector wanted;
  for (int i = 0; i < 6; ++i) {
    // Relative to the target's motion (the error to where it was last tick, as feedforward·T
    // carries the command along with it), the largest speed that still stops on it and does
    // not pass it within this tick (v·T ≤ |e|).
    const double e = target[i] - feedforward[i] * dt - s.q[i];
    const double a = limits.maxAcceleration[i];
    const double brake = std::sqrt(a * a * dt * dt + 2.0 * a * std::fabs(e)) - a * dt;
    wanted[i] = feedforward[i] + std::copysign(brake, e);
  }
  limitAndMove(s, wanted, limits, joints, dt);
}

void brakeJointCommand(JointCommandState& s, const CommandLimits& limits, const JointLimits& joints,
                       double dt) noexcept {
  s.haveTarget = false;
  limitAndMove(s, JointVector::Zero(), limits, joints, dt);
}

}  // namespace isc
