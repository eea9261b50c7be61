#pragma once
// A hand that moves sinusoidally: on every DOF the target is
// offset + amplitude · sin(frequency · t + phase) (m, m, m, rad).
#include <cmath>

#include "drivers/sim/hand_script.hpp"

namespace isc::sim {

struct SineHand final : HandScript {
  MasterVector offset = MasterVector::Zero();
  MasterVector amplitude = MasterVector::Zero();
  MasterVector frequency = MasterVector::Zero();  ///< rad/s
  MasterVector phase = MasterVector::Zero();      ///< rad

  MasterVector target(double t) const noexcept override {
    MasterVector y;
    for (int i = 0; i < 4; ++i) y[i] = offset[i] + amplitude[i] * std::sin(frequency[i] * t + phase[i]);
    return y;
  }
};

/// The operator who keeps reshaping the trajectory and moving along it (and back), with
/// incommensurate frequencies so no two seconds look alike: every part of the tick works.
/// The timing audit, the tick benchmark and the no-system-call test run under it.
/// travel: the device travel a fraction of 1 reaches (SimConfig::deviceTravel).
inline SineHand busyHand(const MasterVector& travel) noexcept {
  SineHand hand;
  hand.amplitude = (MasterVector() << 0.4, 0.4, 0.3, 0.5).finished().cwiseProduct(travel);
  hand.frequency << 0.3, 0.21, 0.17, 0.05;
  hand.phase << 0.0, 1.0, 2.0, 0.0;
  return hand;
}

}  // namespace isc::sim
