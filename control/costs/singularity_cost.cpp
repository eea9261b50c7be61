#include "control/costs/singularity_cost.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/robot/manipulability.hpp"

namespace isc {

ParameterList<SingularityCostParameters> SingularityCostParameters::parameters() {
  using P = SingularityCostParameters;
  static constexpr Parameter<P> kList[] = {
      {"weight", &P::k_S, "m⁶ (barrier), m³ (paper)", Interval::closed(0.0, 1e9), 1.0, "k_S"},
      {"epsilon_m3", &P::epsilon, "m³", Interval::closed(1e-9, 1.0), 1.0, "ε: the barrier acts where w = |det J| < ε"},
      {"floor_m3", &P::w_min, "m³", Interval::closed(1e-12, 1.0), 1.0,
       "w_min < ε, below which the barrier is continued so that H stays finite at w = 0"},
  };
  return kList;
}

std::string SingularityCostParameters::validate() const {
  if (std::string why = checkRanges(*this, parameters()); !why.empty()) return why;
  if (w_min >= epsilon) return "floor_m3: must be below epsilon_m3";
  return {};
}

SingularityCost::SingularityCost(const SingularityCostParameters& parameters) : p_(parameters) {
  if (const std::string problem = p_.validate(); !problem.empty()) throw std::invalid_argument(problem);
}

CostValue SingularityCost::evaluate(const LinkFrames& frames) const noexcept {
  return evaluate(wristCentreJacobian(frames));
}

CostValue SingularityCost::evaluate(const WristCentreJacobian& J) const noexcept {
  CostValue c;
  // Away from singularities (most of the workspace) the determinant alone says H_S = 0; the
  // gradient dw/dq costs several times more and is only formed inside the band.
  const double det = J.detA * J.detB;
  if (p_.barrier == SingularityBarrier::kInverseManipulability ? std::fabs(det) >= p_.epsilon : det > p_.epsilon) {
    return c;
  }
  const Manipulability m = manipulability(J);
  if (p_.barrier == SingularityBarrier::kInverseManipulability) {
    if (m.w >= p_.epsilon) return c;
    // g(w) = (1/w − 1/ε)², g'(w) = −2 (1/w − 1/ε) / w²; below w_min the tangent at w_min.
    const double wf = std::max(m.w, p_.w_min);
    const double e = 1.0 / wf - 1.0 / p_.epsilon;
    const double slope = -2.0 * e / (wf * wf);
    c.H = p_.k_S * (e * e + slope * (m.w - wf));
    c.gradient = (p_.k_S * slope) * m.gradient;
    return c;
  }
  if (m.det > p_.epsilon) return c;
  if (m.w < p_.w_min) {
    // Clamped: the sign of det is kept, as the paper's formula would give on either side.
    c.H = p_.k_S / (m.det >= 0.0 ? p_.w_min : -p_.w_min);
    return c;
  }
  // d det/dq = sign(det) dw/dq.
  const double sign = m.det >= 0.0 ? 1.0 : -1.0;
  c.H = p_.k_S / m.det;
  c.gradient = (-p_.k_S / (m.det * m.det) * sign) * m.gradient;
  return c;
}

}  // namespace isc
