#pragma once
// Simulated haptic device: the test (or the simulated cell) sets the handle state;
// the last command is kept for inspection. Non-finite forces are refused like the
// real driver does.
#include <cmath>

#include "hal/haptic_device.hpp"

namespace isc::hal {

class SimHapticDevice final : public HapticDevice {
 public:
  HapticState read() noexcept override { return state_; }
  HapticWriteResult write(const HapticCommand& command) noexcept override {
    if (!command.force.allFinite()) return HapticWriteResult::rejected;
    lastCommand_ = command;
    if (!command.forcesEnabled) lastCommand_.force.setZero();  // what the device applies
    ++writes_;
    return HapticWriteResult::ok;
  }

  void setState(const HapticState& state) noexcept { state_ = state; }
  HapticState& state() noexcept { return state_; }
  const HapticCommand& lastCommand() const noexcept { return lastCommand_; }
  unsigned writes() const noexcept { return writes_; }

 private:
  HapticState state_{};
  HapticCommand lastCommand_{};
  unsigned writes_ = 0;
};

}  // namespace isc::hal
