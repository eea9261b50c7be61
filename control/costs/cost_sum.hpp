#pragma once
// H(q) = H_JL + H_S + H_C: eq. (18) of the paper plus the collision term, the cost
// the autonomous corrector (eq. 9, 11) descends along the future trajectory.
#include <string>

#include "control/costs/collision_cost.hpp"
#include "control/costs/joint_limit_cost.hpp"
#include "control/costs/singularity_cost.hpp"
#include "control/robot/viper_model.hpp"

namespace isc {

struct CostParameters {
  JointLimitCostParameters joint_limits{};
  SingularityCostParameters singularity{};
  CollisionCostParameters collision{};

  /// Empty when usable; otherwise "joint_limits.<name>: why" etc. Joint-limit bands are
  /// checked against the model's limits by the ConstraintCost constructor.
  std::string validate() const;
};

/// Each term of eq. (18) and the gradient of their sum dH/dq (1/rad).
struct CostBreakdown {
  double H = 0.0;
  double H_JL = 0.0;
  double H_S = 0.0;
  double H_C = 0.0;
  JointVector gradient = JointVector::Zero();
};

class ConstraintCost {
 public:
  /// The gripper arm's joint limits (for H_JL's bands), the cell's shapes and the weights;
  /// the arm's geometry stays with its owner (the corrector's model): the frames are passed
  /// in. Throws std::invalid_argument naming the bad parameter or shape.
  ConstraintCost(const JointLimits& limits, const CollisionScene& scene, const CostParameters& parameters);

  /// H and dH/dq at q of `arm` (the gripper arm); `camera` are the camera arm's link frames
  /// (own base). One FK of q, for callers that have no frames of their own.
  CostBreakdown evaluate(const ViperModel& arm, const JointVector& q, const LinkFrames& camera) const noexcept;
  /// The same from frames of q already computed (one FK shared with the caller); `warm`
  /// (optional) carries H_C's GJK warm starts from one call to the next.
  CostBreakdown evaluate(const LinkFrames& gripper, const JointVector& q, const LinkFrames& camera,
                         CollisionWarmStart* warm = nullptr) const noexcept;
  /// The same with the gripper frames' wrist-centre Jacobian already computed.
  CostBreakdown evaluate(const LinkFrames& gripper, const WristCentreJacobian& wrist, const JointVector& q,
                         const LinkFrames& camera, CollisionWarmStart* warm = nullptr) const noexcept;
  /// The same with the camera arm's shapes placed once for a run of evaluations with the
  /// same camera frames (CollisionCost::placeObstacles); same result bit for bit.
  CostBreakdown evaluate(const LinkFrames& gripper, const WristCentreJacobian& wrist, const JointVector& q,
                         const PlacedObstacles& obstacles, CollisionWarmStart* warm = nullptr) const noexcept;

  const JointLimitCost& jointLimitCost() const noexcept { return joint_limit_; }
  const SingularityCost& singularityCost() const noexcept { return singularity_; }
  const CollisionCost& collisionCost() const noexcept { return collision_; }

 private:
  /// H_JL and H_S at q added to an H_C already evaluated.
  CostBreakdown sum(const JointVector& q, const WristCentreJacobian& wrist, const CostValue& collision) const noexcept;

  JointLimitCost joint_limit_;
  SingularityCost singularity_;
  CollisionCost collision_;
};

}  // namespace isc
