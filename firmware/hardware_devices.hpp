#pragma once
// The real device set of `hal = "hardware"` (the composition root: only isc-firmware's
// main links drivers/). Everything is opened here, at start-up; a device that cannot be
// opened throws with a message naming it.
#include <memory>

#include "firmware/config/system_config.hpp"
#include "firmware/loop/firmware_loop.hpp"

namespace isc {

class HardwareDevices {
 public:
  explicit HardwareDevices(const HardwareConfig& config);
  ~HardwareDevices();
  HardwareDevices(const HardwareDevices&) = delete;
  HardwareDevices& operator=(const HardwareDevices&) = delete;

  Devices devices() noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace isc
