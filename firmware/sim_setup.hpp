#pragma once
// The simulated cell as a system config describes it (`hal = "sim"`, isc-sim, isc-audit,
// the tests): the [sim] values and the geometry the cell shares with the controller. Part
// of the composition roots, like hardware_devices.hpp: the firmware library itself never
// links the simulator (an isc-firmware built with -DISC_WITH_SIM=OFF has none).
#include <memory>

#include "drivers/sim/sim_cell.hpp"
#include "firmware/config/system_config.hpp"
#include "firmware/device_set.hpp"

namespace isc {

sim::SimCellParameters simCellParameters(const SystemConfig& config);

/// isc-firmware's hal = "sim": the cell with a resting hand (deadman held, handle at rest).
std::unique_ptr<DeviceSet> openSimulatedCell(const SystemConfig& config);

}  // namespace isc
