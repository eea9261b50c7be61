#include "control/haptics/master_coupling.hpp"

#include <cmath>
#include <stdexcept>

namespace isc {
namespace {

bool positiveFinite(const auto& v) noexcept { return v.allFinite() && v.minCoeff() > 0.0; }

}  // namespace

std::string MasterCouplingParameters::validate() const {
  if (!K_lambda.allFinite()) return "K_lambda: must be finite";
  if (!std::isfinite(k_u)) return "k_u: must be finite";
  if (!positiveFinite(B_M)) return "B_M: must be finite and > 0";
  if (!positiveFinite(K_M)) return "K_M: must be finite and > 0";
  if (!positiveFinite(tau_max)) return "tau_max: must be finite and > 0";
  return {};
}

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
