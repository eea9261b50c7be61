#pragma once
// The coupling of eq. (17) rendered at the device end of the haptic link, on the device's
// own samples (docs/haptics.md): the firmware sends the set-point ψ = K_M⁻¹ f and whether
// forces are enabled; the device runs PSPM (Lee & Huang, T-RO 2010) on the positions it
// measures itself and applies τ = −B_M ẏ − K_M (y − ψ̄). Delay, loss and jitter of ψ are then
// outside the loop the reservoir guards: the work τ·Δy done at the device stays within
// E(0) + φ(y_0, ψ̄_0) plus the zero-order-hold term, whatever ψ does (tested).
//
// While disabled (forces off, deadman released, no set-point received) the device applies no
// force and the spring is disconnected; it is reconnected at ψ̄ = y (no stored energy), with
// the reservoir as it was: the energy bound carries across, it never grows by a re-enable.
#include "control/haptics/master_coupling.hpp"
#include "control/haptics/pspm_modulator.hpp"

namespace isc {

class DeviceCoupling {
 public:
  /// step() is called every `period` (s), the device's sample time; PSPM runs on the
  /// coupling's K_M, B_M at that period. Throws std::invalid_argument when the parameters are
  /// invalid.
  DeviceCoupling(const MasterCouplingParameters& coupling, double period, const PspmParameters& pspm);

  /// The device end's own switch, the same for every device end (the simulated cell, the
  /// gateway's stand-in, the VirtuoseAPI backend): forces only while the newest command
  /// enabled them, it was received within the link timeout (fresh), and the device's own
  /// deadman is held. Whatever the firmware last sent, a silent link or a released handle
  /// applies nothing.
  static constexpr bool enabledAtDevice(bool commandFresh, bool forcesEnabled, bool deadman) noexcept {
    return commandFresh && forcesEnabled && deadman;
  }

  /// Starts disabled at y_0 with the reservoir at E(0) = pspm.E_0.
  void reset(const MasterVector& y_0) noexcept;

  /// One device sample: y_k measured at the device now, psi the newest set-point received,
  /// enabled whether forces may be applied. Returns τ_k, held over the next period (ZOH).
  /// A non-finite y_k or psi disables (τ = 0) for that sample.
  const MasterVector& step(const MasterVector& y_k, const MasterVector& psi, bool enabled) noexcept;

  const MasterVector& force() const noexcept { return tau_; }
  const MasterVector& psiBar() const noexcept { return pspm_.psiBar(); }
  double reservoir() const noexcept { return pspm_.reservoir(); }
  bool active() const noexcept { return active_; }
  const PspmModulator& pspm() const noexcept { return pspm_; }
  const MasterCoupling& law() const noexcept { return coupling_; }

 private:
  MasterCoupling coupling_;
  PspmModulator pspm_;
  MasterVector yPrev_ = MasterVector::Zero();
  MasterVector tau_ = MasterVector::Zero();
  bool active_ = false;
};

}  // namespace isc
