#include "control/costs/cost_sum.hpp"

#include <cmath>
#include <stdexcept>

namespace isc {

std::string CostParameters::validate() const {
  if (std::string s = joint_limits.validate(); !s.empty()) return "joint_limits." + s;
  if (std::string s = singularity.validate(); !s.empty()) return "singularity." + s;
  if (std::string s = collision.validate(); !s.empty()) return "collision." + s;
  return {};
}

namespace {

const CostParameters& checked(const CostParameters& p) {
  if (const std::string problem = p.validate(); !problem.empty()) throw std::invalid_argument(problem);
  return p;
}

}  // namespace

ConstraintCost::ConstraintCost(const JointLimits& limits, const CollisionScene& scene, const CostParameters& parameters)
    : joint_limit_(limits, checked(parameters).joint_limits),
      singularity_(parameters.singularity),
      collision_(scene, parameters.collision) {}

CostBreakdown ConstraintCost::evaluate(const ViperModel& arm, const JointVector& q,
                                       const LinkFrames& camera) const noexcept {
  LinkFrames frames;
  linkFrames(arm, q, frames);
  return evaluate(frames, q, camera);
}

CostBreakdown ConstraintCost::evaluate(const LinkFrames& gripper, const JointVector& q,
                                       const LinkFrames& camera, CollisionWarmStart* warm) const noexcept {
  return evaluate(gripper, wristCentreJacobian(gripper), q, camera, warm);
}

CostBreakdown ConstraintCost::evaluate(const LinkFrames& gripper, const WristCentreJacobian& wrist,
                                       const JointVector& q, const LinkFrames& camera,
                                       CollisionWarmStart* warm) const noexcept {
  return sum(q, wrist, collision_.evaluate(gripper, camera, nullptr, warm));
}

CostBreakdown ConstraintCost::evaluate(const LinkFrames& gripper, const WristCentreJacobian& wrist,
                                       const JointVector& q, const PlacedObstacles& obstacles,
                                       CollisionWarmStart* warm) const noexcept {
  return sum(q, wrist, collision_.evaluate(gripper, obstacles, nullptr, warm));
}

CostBreakdown ConstraintCost::sum(const JointVector& q, const WristCentreJacobian& wrist,
                                  const CostValue& c) const noexcept {
  const CostValue jl = joint_limit_.evaluate(q);
  const CostValue s = singularity_.evaluate(wrist);
  CostBreakdown b;
  b.H_JL = jl.H;
  b.H_S = s.H;
  b.H_C = c.H;
  b.H = jl.H + s.H + c.H;
  b.gradient = jl.gradient + s.gradient + c.gradient;
  return b;
}

}  // namespace isc
