#pragma once
// Simulated haptic device: the test (or the simulated cell) sets the handle state;
// the last command is kept for inspection. Non-finite forces are refused like the
// real driver does.
#include <cmath>

#include "hal/haptic_device.hpp"

namespace isc::sim {

class SimHapticDevice final : public hal::HapticDevice {
 public:
  hal::HapticState read() noexcept override { return state_; }
  hal::HapticWriteResult write(const hal::HapticCommand& command) noexcept override {
    if (!command.force.allFinite()) return hal::HapticWriteResult::kRejected;
    lastCommand_ = command;
    if (!command.forcesEnabled) lastCommand_.force.setZero();  // what the device applies
    ++writes_;
    return hal::HapticWriteResult::kOk;
  }

  void setState(const hal::HapticState& state) noexcept { state_ = state; }
  hal::HapticState& state() noexcept { return state_; }
  const hal::HapticCommand& lastCommand() const noexcept { return lastCommand_; }
  unsigned writes() const noexcept { return writes_; }

 private:
  hal::HapticState state_{};
  hal::HapticCommand lastCommand_{};
  unsigned writes_ = 0;
};

}  // namespace isc::sim
