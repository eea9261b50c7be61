#include "control/haptics/master_coupling.hpp"

#include <cmath>
#include <stdexcept>

namespace isc {

ParameterList<MasterCouplingParameters> MasterCouplingParameters::parameters() {
  using P = MasterCouplingParameters;
  static constexpr Parameter<P> kList[] = {
      {"k_lambda", &P::K_lambda, "1/m", Interval::closed(0.0, 1e4), 1.0, "K_λ of eq. (14): λ per m of handle travel, ×3"},
      {"k_u", &P::k_u, "1/rad", Interval::closed(0.0, 1e4), 1.0, "λ_u per rad of the fourth DOF (motion along the trajectory)"},
      {"damping", &P::B_M, "N·s/m, N·m·s/rad", Interval::closed(1e-6, 1e3), 1.0, "B_M of eq. (15), on the 4 DOFs"},
      {"stiffness", &P::K_M, "N/m, N·m/rad", Interval::closed(1e-6, 1e5), 1.0, "K_M of eq. (15): the soft centring spring, on the 4 DOFs"},
      {"max_force", &P::tau_max, "N, N·m", Interval::closed(1e-3, 100.0), 1.0, "the device's force limits, on the 4 DOFs"},
  };
  return kList;
}

std::string MasterCouplingParameters::validate() const { return checkRanges(*this, parameters()); }

MasterCoupling::MasterCoupling(const MasterCouplingParameters& parameters) : p_(parameters) {
  if (const std::string problem = p_.validate(); !problem.empty()) throw std::invalid_argument(problem);
}

MasterCommand MasterCoupling::command(const MasterVector& y_M) const noexcept {
  MasterCommand c;
  if (!y_M.allFinite()) return c;
  c.lambda = p_.K_lambda.cwiseProduct(y_M.head<3>());
  c.lambda_u = p_.k_u * y_M[3];
  return c;
}

MasterVector MasterCoupling::setPosition(const Vec3& f) const noexcept {
  MasterVector psi = MasterVector::Zero();
  if (!f.allFinite()) return psi;
  psi.head<3>() = f.cwiseQuotient(p_.K_M.head<3>());
  return psi;
}

MasterVector MasterCoupling::force(const MasterVector& y_M, const MasterVector& y_M_dot,
                                   const MasterVector& psi_bar) const noexcept {
  if (!y_M.allFinite() || !y_M_dot.allFinite() || !psi_bar.allFinite()) return MasterVector::Zero();
  MasterVector tau = -p_.B_M.cwiseProduct(y_M_dot) - p_.K_M.cwiseProduct(y_M - psi_bar);
  // Huge finite inputs can overflow to inf − inf = NaN: no force is safer than a guess.
  for (int i = 0; i < kMasterDofs; ++i) {
    if (std::isnan(tau[i])) tau[i] = 0.0;
  }
  return tau.cwiseMax(-p_.tau_max).cwiseMin(p_.tau_max);
}

}  // namespace isc
