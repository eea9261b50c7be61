#include "drivers/sim/scripted_hand.hpp"

namespace isc::sim {

MasterVector ScriptedHand::target(double t) const noexcept {
  MasterVector fraction = MasterVector::Zero();
  for (const HandWindow& w : windows_) {
    if (t >= w.from && t < w.to) {
      fraction.head<3>() += w.lambda;
      fraction[3] += w.lambdaU;
    }
  }
  return (fraction.cwiseMax(-1.0).cwiseMin(1.0).array() * travel_.array()).matrix();
}

}  // namespace isc::sim
