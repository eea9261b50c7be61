#pragma once
// A clock the test or the lock-step simulator advances by hand (ArduPilot SITL style):
// runs are reproducible to the bit.
#include "hal/clock.hpp"

namespace isc::sim {

class SimulatedClock final : public hal::Clock {
 public:
  explicit SimulatedClock(double start = 0.0) noexcept : now_(start) {}
  double now() const noexcept override { return now_; }
  void set(double t) noexcept { now_ = t; }
  void advance(double dt) noexcept { now_ += dt; }

 private:
  double now_;
};

}  // namespace isc::sim
