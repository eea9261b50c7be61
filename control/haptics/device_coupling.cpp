#include "control/haptics/device_coupling.hpp"

namespace isc {
DeviceCoupling::DeviceCoupling(const MasterCouplingParameters& coupling, double period, const PspmParameters& pspm)
    : coupling_(coupling), pspm_(coupling, period, pspm) {
  reset(MasterVector::Zero());
}

void DeviceCoupling::reset(const MasterVector& y_0) noexcept {
  const MasterVector y = y_0.allFinite() ? y_0 : MasterVector::Zero();
  pspm_.reset(y, y, pspm_.parameters().E_0);
  yPrev_ = y;
  tau_.setZero();
  active_ = false;
}

const MasterVector& DeviceCoupling::step(const MasterVector& y_k, const MasterVector& psi, bool enabled) noexcept {
  if (!enabled || !y_k.allFinite() || !psi.allFinite()) {
    if (y_k.allFinite()) yPrev_ = y_k;
    tau_.setZero();
    active_ = false;
    return tau_;
  }
  if (!active_) {
    // Reconnect the spring where the handle is: φ = 0 and nothing harvested this sample, E as
    // it was. The damper acts at once on the true backward difference (yPrev_ followed the
    // handle while disabled), so the next sample's harvest pays only for damping applied.
    pspm_.reset(y_k, y_k, pspm_.reservoir());
    active_ = true;
  }
  const MasterVector& psiBar = pspm_.update(y_k, psi);
  // The backward difference PSPM's harvested dissipation assumes (as in the firmware).
  const MasterVector yDot = (y_k - yPrev_) / pspm_.period();
  yPrev_ = y_k;
  tau_ = coupling_.force(y_k, yDot, psiBar);
  return tau_;
}

}  // namespace isc
