#pragma once
// hal::Clock — the firmware's time base.
namespace isc::hal {

/// Monotonic time in seconds (s) since an arbitrary epoch (CLOCK_MONOTONIC on the
/// target). Every timestamp in hal/ value types is on this clock, so ages are
/// differences of two now() values. Never jumps backwards; never blocks.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual double now() const noexcept = 0;
};

}  // namespace isc::hal
