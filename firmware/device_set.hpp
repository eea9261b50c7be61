#pragma once
// The devices one isc-firmware runs on, opened from the system config: the real drivers
// (hal = "hardware", hardware_devices.hpp) or the simulated cell (hal = "sim",
// sim_setup.hpp). The composition root's only choice; the loop sees hal::Devices either way.
#include <memory>
#include <string>

#include "firmware/config/system_config.hpp"
#include "hal/devices.hpp"

namespace isc {

class DeviceSet {
 public:
  virtual ~DeviceSet() = default;
  virtual hal::Devices devices() noexcept = 0;
  /// After each tick: the simulated cell advances its world; real devices do nothing.
  virtual void afterTick() noexcept {}
  /// Outside the loop (the housekeeping thread): re-opens what must be re-opened.
  /// Returns a message when something was refused, empty otherwise.
  virtual std::string maintain() { return {}; }
  /// After the loop has ended: writes what was kept in memory during the run (the candump
  /// logs). Returns what failed, empty when everything was written.
  virtual std::string finish() { return {}; }
  /// After the loop: what the links carried and lost, one line (empty for the simulated cell).
  virtual std::string linkReport() const { return {}; }
};

/// Opens the devices config.hal names (start-up; throws naming the device that failed).
std::unique_ptr<DeviceSet> openDevices(const SystemConfig& config);

}  // namespace isc
