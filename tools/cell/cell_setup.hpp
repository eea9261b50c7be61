#pragma once
// What isc-cell plays, from the cell config the firmware runs and an optional scenario:
// every [hardware] peer's far end (addresses and ports swapped: the cell binds the
// firmware's peer and sends to the firmware's own address), the simulated cell's dynamics
// from the config ([sim], the geometry), and from the scenario the initial state (arms'
// q0, object), the [[hand]] windows and the [[fault]] entries the device end applies.
#include "drivers/sim/bench_cell.hpp"
#include "firmware/config/system_config.hpp"
#include "tools/sim/scenario.hpp"

namespace isc {

/// Throws ConfigError naming the key for what the cell cannot play (a haptic backend other
/// than the UDP gateway, a fault kind with no device end: haptic_delay, loop_stall).
sim::BenchCellConfig benchCellConfig(const SystemConfig& config, const Scenario* scenario);

}  // namespace isc
