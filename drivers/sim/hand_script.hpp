#pragma once
// The simulated operator: where the hand wants the handle over time.
#include "control/haptics/master_types.hpp"
#include "control/math/types.hpp"

namespace isc::sim {

/// The operator's intended device position (m, m, m, rad) over time; the hand pulls the
/// handle toward it through a spring-damper, so the cues really push the hand back.
class HandScript {
 public:
  virtual ~HandScript() = default;
  virtual MasterVector target(double t) const noexcept = 0;
  virtual bool deadman(double /*t*/) const noexcept { return true; }
};

/// A hand that holds the deadman and leaves the handle at rest.
struct RestingHand final : HandScript {
  MasterVector target(double) const noexcept override { return MasterVector::Zero(); }
};

}  // namespace isc::sim
