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
       "ε of Q†_W = (QᵀWQ + εI)⁻¹QᵀW: finite where Q loses rank"},
      {"rotation_length_m", &P::rotationLength, "m", Interval::closed(0.0, 10.0), 1.0,
       "ℓ of the metric W = diag(I₃, ℓ²I₃) in which Q†_W fits λ_A to Π: rad/s counted as m/s at ℓ "
       "(1 m: the unweighted Q†)"},
      {"max_force_n", &P::maxForce, "N", Interval::closed(1e-3, 100.0), 1.0, "each component of the cue clamped"},
  };
  return kList;
}

std::string ForceCueParameters::validate() const { return checkRanges(*this, parameters()); }

ForceCue forceCue(const Trajectory& trajectory, const std::array<double, kMaxControlPoints>& gains,
                  const ControlPointTwists& correction, int firstMovable, const ForceCueParameters& params) noexcept {
  // Q†_W Π = (QᵀWQ + εI)⁻¹ QᵀWΠ, accumulated point by point: 3×3 work per point, no 6(n+1)×3
  // matrix. W = S², S = diag(I₃, ℓ I₃): with the angular rows of Q_i and Π_i scaled by ℓ, it is
  // the unweighted formula on (SQ, SΠ). QᵀWΠ is kept in its linear and angular rows' parts,
  // so the cue can say which of the two it comes from.
  const double l = params.rotationLength;
  Mat3 QtWQ = Mat3::Zero();
  Vec3 QtWPiLinear = Vec3::Zero();
  Vec3 QtWPiAngular = Vec3::Zero();
  const int n = trajectory.controlPointCount();
  for (int i = firstMovable < 0 ? 0 : firstMovable; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    MotionDirectionMatrix Qi = gains[k] * motionDirections(trajectory.position().controlPoint(i));
    Qi.bottomRows<3>() *= l;
    QtWQ += Qi.transpose() * Qi;
    QtWPiLinear += Qi.topRows<3>().transpose() * correction[k].linear;
    QtWPiAngular += Qi.bottomRows<3>().transpose() * (l * correction[k].angular);
  }
  ForceCue cue;
  const Vec3 QtWPi = QtWPiLinear + QtWPiAngular;
  if (!QtWPi.allFinite() || QtWPi.isZero(0.0)) return cue;
  const Eigen::LDLT<Mat3> normal(QtWQ + params.regularisation * Mat3::Identity());
  cue.lambdaA = normal.solve(QtWPi);
  cue.lambdaAngular = normal.solve(QtWPiAngular);
  cue.f = (params.K_tau.array() * cue.lambdaA.array()).matrix().cwiseMax(-params.maxForce).cwiseMin(params.maxForce);
  if (!cue.f.allFinite()) cue = ForceCue{};
  return cue;
}

}  // namespace isc
