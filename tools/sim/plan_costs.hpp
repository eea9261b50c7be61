#pragma once
// The cost terms along the remaining planned trajectory. The loop only publishes ∫H du and
// the terms at the current pose; the paper's Figs. 7c and 8c show which constraint the
// plan runs into, so isc-sim evaluates each term on the corrector's own grid, off the loop.
#include "control/corrector/corrector.hpp"
#include "control/robot/viper_kinematics.hpp"
#include "control/trajectory/trajectory.hpp"

namespace isc {

struct PlanCosts {
  double jl = 0.0, s = 0.0, c = 0.0;  ///< ∫ H_JL du, ∫ H_S du, ∫ H_C du over [u, 1]
  double maxJl = 0.0, maxS = 0.0;     ///< max over the samples
  double minMargin = 0.0;             ///< rad, over the samples' IK joints
  int marginJoint = 0;                ///< 1-based joint with that margin
};

/// Samples [u, 1] as the corrector does, continuing the IK from `seed` (the measured joints).
PlanCosts planCosts(const CorrectorModel& probe, const ViperModel& arm, const Trajectory& trajectory, double u,
                    const Pose& baseToObject, JointVector seed, const LinkFrames& camera);

}  // namespace isc
