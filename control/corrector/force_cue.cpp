#include "control/corrector/force_cue.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "control/trajectory/motion_directions.hpp"

namespace isc {

ParameterList<ForceCueParameters> ForceCueParameters::parameters() {
  using P = ForceCueParameters;
  static constexpr Parameter<P> kList[] = {
      {"k_tau", &P::K_tau, "N·s", Interval::closed(0.0, 1e6), 1.0, "K_τ, diagonal: force per unit of λ-rate"},
      {"regularisation", &P::regularisation, "", Interval::closed(1e-12, 0.999), 1.0,
       "ε of Q† = (QᵀQ + εI)⁻¹Qᵀ: finite where Q loses rank"},
      {"max_force_n", &P::maxForce, "N", Interval::closed(1e-3, 100.0), 1.0, "each component of the cue clamped"},
  };
  return kList;
}

std::string ForceCueParameters::validate() const { return checkRanges(*this, parameters()); }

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
