#pragma once
// A cell for corrector tests: the gripper arm (ViSP's Viper S850), an object in front
// of it, an initial trajectory from the arm's pose to the pre-grasp pose, and costs.
#include <memory>
#include <random>

#include "control/corrector/corrector.hpp"
#include "control/trajectory/initial_trajectory.hpp"
#include "control/trajectory/trajectory_parameters.hpp"

namespace isc::test {

struct CorrectorCell {
  ViperModel arm;
  Pose baseToObject;
  JointVector q0;
  TrajectoryParameters trajectoryParams;
  CostParameters costParams;
  CollisionScene scene;
  CorrectorParameters correctorParams;
  LinkFrames cameraFrames;  ///< camera arm frames (own base), far away unless a test moves them

  CorrectorCell();
  /// The gripper pose in the object frame at q0.
  Pose startInObject() const;
  Trajectory initial() const;
  std::unique_ptr<ConstraintCost> cost() const;
  std::unique_ptr<Corrector> corrector() const;
};

/// x_i += eps ẋ_A,i, p_i <- exp(eps ω_A,i) p_i for every control point.
void applyCorrection(Trajectory& t, const ControlPointTwists& twist, double eps);

/// A random reshaping of the movable part of t (i >= firstMovable): positions moved by up
/// to `reach` m, orientations by up to `turn` rad.
Trajectory randomlyReshaped(const Trajectory& t, int firstMovable, double reach, double turn, std::mt19937_64& rng);

}  // namespace isc::test
