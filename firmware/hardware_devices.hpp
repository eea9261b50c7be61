#pragma once
// The real device set of `hal = "hardware"` (the composition root: only isc-firmware's
// main links drivers/). Everything is opened here, at start-up; a device that cannot be
// opened throws with a message naming it.
#include <memory>
#include <string>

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
  /// Outside the loop (the housekeeping thread): re-opens what must be re-opened (the
  /// vision segment). Returns a message when something was refused, empty otherwise.
  std::string maintain();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A user or group given by name or number, as uid/gid (start-up; throws naming it).
uid_t resolveUser(const std::string& nameOrId, const std::string& key);
gid_t resolveGroup(const std::string& nameOrId, const std::string& key);

}  // namespace isc
