#include "firmware/device_set.hpp"

#include <stdexcept>

#include "firmware/hardware_devices.hpp"
#ifdef ISC_WITH_SIM
#include "firmware/sim_setup.hpp"
#endif

namespace isc {

std::unique_ptr<DeviceSet> openDevices(const SystemConfig& config) {
  if (config.hal == "hardware") return std::make_unique<HardwareDevices>(config.hardware, config.controller);
#ifdef ISC_WITH_SIM
  return openSimulatedCell(config);
#else
  throw std::runtime_error(config.file + ": hal = \"sim\": this isc-firmware is built without the simulated cell "
                           "(-DISC_WITH_SIM=OFF)");
#endif
}

}  // namespace isc
