#pragma once
// The scripted operator of a scenario (docs/simulation.md, [[hand]] windows): overlapping
// windows add; outside them the hand rests at 0.
#include <vector>

#include "drivers/sim/hand_script.hpp"

namespace isc::sim {

struct HandWindow {
  double from = 0.0;  ///< s
  double to = 0.0;    ///< s
  Vec3 lambda = Vec3::Zero();  ///< fractions of travel in [-1, 1] on the three command DOFs
  double lambdaU = 0.0;        ///< fraction of travel on the fourth DOF
};

class ScriptedHand final : public HandScript {
 public:
  /// travel: the device travel that a fraction of 1 reaches (m, m, m, rad).
  ScriptedHand(std::vector<HandWindow> windows, const MasterVector& travel) : windows_(std::move(windows)), travel_(travel) {}
  MasterVector target(double t) const noexcept override;

 private:
  std::vector<HandWindow> windows_;
  MasterVector travel_;
};

}  // namespace isc::sim
