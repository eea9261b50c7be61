#pragma once
// Motion along the planned trajectory commanded by the operator's fourth device DOF, λ_u
// (Sect. III-B): u moves forward or backward, never outside [0, 1], with the gripper's Cartesian
// speed and its rate of change bounded, and only once the autonomous correction has settled.
#include "control/trajectory/trajectory.hpp"
#include "control/trajectory/trajectory_parameters.hpp"

namespace isc {

class AlongTrajectoryMotion {
 public:
  /// Keeps v_max, a_max, ω_max of params (must be valid); starts at rest at u.
  explicit AlongTrajectoryMotion(const TrajectoryParameters& params, double u = 0.0) noexcept;

  /// One tick of dt (s). λ_u in [-1, 1] (clamped; non-finite counts as 0) asks for the path
  /// speed λ_u v_max (m/s). The speed follows it at no more than a_max (m/s²), then
  ///   du/dt = v / ‖dγ/du(u)‖, additionally bounded by ω_max / ‖ω_u(u)‖,
  /// so ‖dγ/dt‖ <= v_max and the angular speed <= ω_max. While correctionActive, u is held and
  /// the speed reset to 0 at once: the corrector may move control points ahead of u, and the
  /// paper moves along the trajectory only "when all the autonomous corrections are completed".
  /// At u = 0 or 1 the speed is reset to 0 too. Returns the new u; non-positive or non-finite dt
  /// leaves the state unchanged.
  double step(const Trajectory& trajectory, double lambdaU, bool correctionActive, double dt) noexcept;

  double u() const noexcept { return u_; }
  /// du/dt of the last step (1/s).
  double parameterRate() const noexcept { return rate_; }
  /// Signed commanded path speed v (m/s), positive towards u = 1.
  double speed() const noexcept { return speed_; }
  /// Sets u (clamped to [0, 1]) and stops, e.g. after re-planning.
  void reset(double u) noexcept;

 private:
  double maxSpeed_;
  double maxAcceleration_;
  double maxAngularSpeed_;
  double u_ = 0.0;
  double speed_ = 0.0;
  double rate_ = 0.0;
};

}  // namespace isc
