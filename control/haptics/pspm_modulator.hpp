#pragma once
// Passive set-position modulation (Lee & Huang, T-RO 2010), used in Sect. III-D to
// turn the arbitrary set-position ψ = K_M⁻¹ f of eq. (17) into a ψ̄ that keeps the
// master passive whatever delays, losses and jumps ψ suffers. Once per tick k:
//   φ(y, a)  = ½ (y − a)ᵀ K_M (y − a)                       spring energy (J)
//   D(k−1)   = (y_k − y_{k−1})ᵀ B_M (y_k − y_{k−1}) / T      harvested dissipation (J)
//   ψ̄(k)     = argmin ‖a − ψ(k)‖  s.t.  φ(y_k, a) − φ(y_k, ψ̄(k−1)) <= E(k−1) + D(k−1)
//   E(k)     = E(k−1) + D(k−1) − [φ(y_k, ψ̄(k)) − φ(y_k, ψ̄(k−1))], clamped to [0, E_max]
// D comes from sampled positions: by Cauchy–Schwarz it never exceeds what a damper B_M
// dissipates over the tick, and no noisy differentiated velocity enters the budget.
//
// K_M and B_M are the coupling's own spring and damper (MasterCouplingParameters) and T the
// period the modulator is sampled at: the constructor takes them from there, so the budget is
// always computed with the spring that stores the energy and the damper that dissipates it.
#include <string>

#include "control/haptics/master_coupling.hpp"
#include "control/haptics/master_types.hpp"
#include "control/parameters/parameter.hpp"

namespace isc {

/// Fixed bisection count of the 1-D multiplier search: 2^-60 of the bracket, far below
/// double rounding of μ, at a fixed cost per tick.
inline constexpr int kPspmBisectionIterations = 60;

/// PSPM's own parameters: the reservoir. K_M, B_M and T are not here (see the header comment).
struct PspmParameters {
  double E_max = 0.5;   ///< reservoir cap (J): stored energy cannot come back as a burst
  double E_0 = 0.0;     ///< initial reservoir E(0) (J), 0 <= E_0 <= E_max

  /// The file's keys for these members, with unit, range and doc (the initialisers are the
  /// defaults).
  static ParameterList<PspmParameters> parameters();
  std::string validate() const;
};

class PspmModulator {
 public:
  /// K_M, B_M from `coupling` (N/m ×3, N·m/rad; N·s/m ×3, N·m·s/rad), T = `period` (s), the
  /// period update() is called at. Throws std::invalid_argument when K_M, B_M or T is not
  /// finite and > 0, or with validate()'s message. Starts at rest: y = ψ̄ = 0, E = E_0.
  PspmModulator(const MasterCouplingParameters& coupling, double period, const PspmParameters& parameters);

  /// Restarts from device position y_0 (m, rad) with ψ̄(0) = psi_bar_0 and E(0) = E_0
  /// (clamped to [0, E_max]).
  void reset(const MasterVector& y_0, const MasterVector& psi_bar_0, double E_0) noexcept;

  /// One tick: the sampled y_k and the latest ψ(k) (hold the last one on a lost update).
  /// Returns ψ̄(k); ψ̄(k) == ψ(k) exactly whenever the reservoir allows it. A non-finite
  /// ψ(k) is replaced by ψ̄(k−1); a non-finite y_k leaves the state untouched.
  const MasterVector& update(const MasterVector& y_k, const MasterVector& psi_k) noexcept;

  const MasterVector& psiBar() const noexcept { return psi_bar_; }
  double reservoir() const noexcept { return E_; }            ///< E(k) (J)
  double lastHarvest() const noexcept { return last_D_; }     ///< D(k−1) (J)
  /// φ(y, a) (J).
  double springEnergy(const MasterVector& y, const MasterVector& a) const noexcept;
  const PspmParameters& parameters() const noexcept { return p_; }
  const MasterVector& stiffness() const noexcept { return K_M_; }  ///< K_M, the coupling's
  const MasterVector& damping() const noexcept { return B_M_; }    ///< B_M, the coupling's
  double period() const noexcept { return T_; }                    ///< T (s)

 private:
  PspmParameters p_;
  MasterVector K_M_;
  MasterVector B_M_;
  double T_;
  MasterVector y_prev_ = MasterVector::Zero();
  MasterVector psi_bar_ = MasterVector::Zero();
  double E_ = 0.0;
  double last_D_ = 0.0;
};

}  // namespace isc
