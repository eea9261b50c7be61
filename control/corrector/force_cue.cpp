#include "control/corrector/force_cue.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "control/trajectory/motion_directions.hpp"

namespace isc {

const char* ForceCueParameters::validate() const noexcept {
  if (!K_tau.allFinite() || (K_tau.array() < 0.0).any()) return "k_tau: must be finite and >= 0";
  if (!(regularisation > 0.0 && regularisation < 1.0)) return "regularisation: must be in (0, 1)";
  if (!(maxForce > 0.0 && maxForce <= 100.0)) return "max_force_n: must be in (0, 100] N";
  return "";
}

ForceCue forceCue(const Trajectory& trajectory, const std::array<double, kMaxControlPoints>& gains,
                  const ControlPointTwists& correction, int firstMovable, const ForceCueParameters& params) noexcept {
  // Q†Π = (QᵀQ + εI)⁻¹ QᵀΠ, accumulated point by point: 3×3 work per point, no 6(n+1)×3 matrix.
  Mat3 QtQ = Mat3::Zero();
  Vec3 QtPi = Vec3::Zero();
  const int n = trajectory.controlPointCount();
  for (int i = firstMovable < 0 ? 0 : firstMovable; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const MotionDirectionMatrix Qi = gains[k] * motionDirections(trajectory.position().controlPoint(i));
    Vec6 Pi;
    Pi << correction[k].linear, correction[k].angular;
    QtQ += Qi.transpose() * Qi;
    QtPi += Qi.transpose() * Pi;
  }
  ForceCue cue;
  if (!QtPi.allFinite() || QtPi.isZero(0.0)) return cue;
  cue.lambdaA = (QtQ + params.regularisation * Mat3::Identity()).ldlt().solve(QtPi);
  cue.f = (params.K_tau.array() * cue.lambdaA.array()).matrix().cwiseMax(-params.maxForce).cwiseMin(params.maxForce);
  if (!cue.f.allFinite()) cue = ForceCue{};
  return cue;
}

}  // namespace isc
