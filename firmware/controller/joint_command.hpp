#pragma once
// One tick of an arm's joint command towards the joints its target pose asks for, within
// the joint velocity and acceleration limits, arriving without overshoot.
//
// Each joint's velocity is the target's own (feedforward, so a moving target is followed
// without lag) plus the largest velocity that can still be braked to rest on the target:
// v·T + v²/(2a) ≤ |e|, i.e. v_b = sign(e) (√(a²T² + 2a|e|) − aT), which is e/T near the
// target. Commanding e/T alone under an acceleration limit (the command's first law) is an
// undamped oscillator: from rest it reaches the target at √(2a|e|) and overshoots by as
// much as it started off, for ever, and noise on the target pumps it — the wrist wandering
// at the goal and the command ringing after u = 1 (docs/corrector.md, "The joint command").
#include "control/math/types.hpp"
#include "control/robot/joint_limits.hpp"
#include "firmware/controller/controller_config.hpp"

namespace isc {

struct JointCommandState {
  JointVector q = JointVector::Zero();           ///< the command (rad)
  JointVector qdot = JointVector::Zero();        ///< its velocity over the last tick (rad/s)
  JointVector target = JointVector::Zero();      ///< the last target (rad)
  bool haveTarget = false;                       ///< target holds one (its velocity can be taken)
};

/// Moves s.q one tick of dt towards `target` (the IK of the pose the arm should take),
/// clamped to the soft joint limits; s.qdot is the realised velocity.
void stepJointCommand(JointCommandState& s, const JointVector& target, const CommandLimits& limits,
                      const JointLimits& joints, double dt) noexcept;

/// No target this tick (hold, or no IK): brake to rest within the acceleration limit.
void brakeJointCommand(JointCommandState& s, const CommandLimits& limits, const JointLimits& joints,
                       double dt) noexcept;

}  // namespace isc
