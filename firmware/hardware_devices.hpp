#pragma once
// The real device set of `hal = "hardware"` (the composition root: only isc-firmware's
// main links drivers/). Everything is opened here, at start-up; a device that cannot be
// opened throws with a message naming it.
#include <memory>
#include <string>

#include "firmware/config/system_config.hpp"
#include "firmware/device_set.hpp"

namespace isc {

class HardwareDevices final : public DeviceSet {
 public:
  /// controller: where the haptic coupling runs and its parameters ([haptics] coupling =
  /// "device": the Virtuose backend makes its device end render it, docs/haptics.md).
  HardwareDevices(const HardwareConfig& config, const ControllerConfig& controller);
  ~HardwareDevices() override;
  HardwareDevices(const HardwareDevices&) = delete;
  HardwareDevices& operator=(const HardwareDevices&) = delete;

  hal::Devices devices() noexcept override;
  /// Re-opens the vision segment when its writer re-created it or it was truncated.
  std::string maintain() override;
  /// Writes the candump logs ([hardware.<arm>] candump_file) recorded during the run.
  std::string finish() override;
  /// Every link's counters (received, accepted, missing, stale, invalid, …), for the exit line.
  std::string linkReport() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A user or group given by name or number, as uid/gid (start-up; throws naming it).
uid_t resolveUser(const std::string& nameOrId, const std::string& key);
gid_t resolveGroup(const std::string& nameOrId, const std::string& key);

}  // namespace isc
