#include "control/haptics/pspm_modulator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace isc {

ParameterList<PspmParameters> PspmParameters::parameters() {
  using P = PspmParameters;
  static constexpr Parameter<P> kList[] = {
      {"max_energy_j", &P::E_max, "J", Interval::closed(0.0, 100.0), 1.0, "the reservoir's cap: stored energy cannot come back as a burst"},
      {"initial_energy_j", &P::E_0, "J", Interval::closed(0.0, 100.0), 1.0, "E(0), at most max_energy_j"},
  };
  return kList;
}

std::string PspmParameters::validate() const {
  if (std::string why = checkRanges(*this, parameters()); !why.empty()) return why;
  if (E_0 > E_max) return "initial_energy_j: must be at most max_energy_j";
  return {};
}

PspmModulator::PspmModulator(const MasterCouplingParameters& coupling, double period, const PspmParameters& parameters)
    : p_(parameters), K_M_(coupling.K_M), B_M_(coupling.B_M), T_(period) {
  if (!K_M_.allFinite() || K_M_.minCoeff() <= 0.0) throw std::invalid_argument("pspm: the coupling's K_M must be finite and > 0");
  if (!B_M_.allFinite() || B_M_.minCoeff() <= 0.0) throw std::invalid_argument("pspm: the coupling's B_M must be finite and > 0");
  if (!std::isfinite(T_) || T_ <= 0.0) throw std::invalid_argument("pspm: the period must be finite and > 0");
  if (const std::string problem = p_.validate(); !problem.empty()) throw std::invalid_argument(problem);
  E_ = p_.E_0;
}

void PspmModulator::reset(const MasterVector& y_0, const MasterVector& psi_bar_0, double E_0) noexcept {
  y_prev_ = y_0.allFinite() ? y_0 : MasterVector::Zero();
  psi_bar_ = psi_bar_0.allFinite() ? psi_bar_0 : y_prev_;
  E_ = std::isfinite(E_0) ? std::clamp(E_0, 0.0, p_.E_max) : 0.0;
  last_D_ = 0.0;
}

double PspmModulator::springEnergy(const MasterVector& y, const MasterVector& a) const noexcept {
  const MasterVector e = y - a;
  return 0.5 * e.dot(K_M_.cwiseProduct(e));
}

const MasterVector& PspmModulator::update(const MasterVector& y_k, const MasterVector& psi_k) noexcept {
  if (!y_k.allFinite()) return psi_bar_;
  const MasterVector dy = y_k - y_prev_;
  const double D = dy.dot(B_M_.cwiseProduct(dy)) / T_;
  last_D_ = D;
  y_prev_ = y_k;
  const MasterVector target = psi_k.allFinite() ? psi_k : psi_bar_;
  const double phi_prev = springEnergy(y_k, psi_bar_);
  const double bound = phi_prev + E_ + D;  // φ(y_k, ψ̄(k)) may reach this (J)

  MasterVector next;
  if (springEnergy(y_k, target) <= bound) {
    next = target;
  } else {
    // KKT of the projection onto {a : φ(y_k, a) <= bound}: a_i = y_i + δ_i / (1 + μ k_i),
    // δ = ψ − y, with μ > 0 the root of the decreasing g(μ) = φ(μ) − bound. Since every
    // 1 + μ k_i >= 1 + μ k_min, μ_hi = (sqrt(φ(0)/bound) − 1)/k_min is feasible; bisection
    // keeps hi feasible, so the returned point always satisfies the constraint (up to rounding,
    // absorbed by the clamp of E below). bound = 0 leaves only a = y_k.
    const MasterVector delta = target - y_k;
    const double phi0 = springEnergy(y_k, target);
    if (!(bound > 0.0)) {
      next = y_k;
    } else {
      const double k_min = K_M_.minCoeff();
      double lo = 0.0;
      double hi = (std::sqrt(phi0 / bound) - 1.0) / k_min;
      const auto phiAt = [&](double mu) noexcept {
        double phi = 0.0;
        for (int i = 0; i < kMasterDofs; ++i) {
          const double e = delta[i] / (1.0 + mu * K_M_[i]);
          phi += 0.5 * K_M_[i] * e * e;
        }
        return phi;
      };
      for (int it = 0; it < kPspmBisectionIterations; ++it) {
        const double mid = 0.5 * (lo + hi);
        if (phiAt(mid) <= bound) {
          hi = mid;
        } else {
          lo = mid;
        }
      }
      for (int i = 0; i < kMasterDofs; ++i) next[i] = y_k[i] + delta[i] / (1.0 + hi * K_M_[i]);
    }
  }
  psi_bar_ = next;
  E_ = std::clamp(E_ + D - (springEnergy(y_k, psi_bar_) - phi_prev), 0.0, p_.E_max);
  return psi_bar_;
}

}  // namespace isc
