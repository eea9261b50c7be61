#pragma once
// The firmware's loop on the simulated cell, in lock-step: one tick, then the cell's step
// of one period. The one harness of isc-sim, isc-audit, the tick benchmark and the
// closed-loop tests; isc-firmware's hal = "sim" paces the same cell in real time instead
// (openSimulatedCell).
#include <cstdint>
#include <functional>
#include <vector>

#include "drivers/sim/hand_script.hpp"
#include "drivers/sim/sim_cell.hpp"
#include "firmware/config/system_config.hpp"
#include "firmware/loop/firmware_loop.hpp"
#include "firmware/telemetry/telemetry_ring.hpp"

namespace isc {

class SimulatedLoop {
 public:
  /// Puts a device between the cell and the loop (a test's fault injection); start-up only.
  using WrapDevices = std::function<Devices(const Devices&)>;

  /// The cell as the config's [sim] table describes it, driven by `hand` (which must
  /// outlive the run). telemetryCapacity: records in a telemetry ring in process memory
  /// (0: no telemetry phase); phaseClock: the loop's phase timing (null: not timed).
  /// Throws on a bad config, like FirmwareLoop.
  SimulatedLoop(const SystemConfig& config, const sim::HandScript& hand, std::uint32_t telemetryCapacity = 0,
                PhaseTimer::Clock phaseClock = nullptr, const WrapDevices& wrapDevices = {});

  /// Starts the loop and runs `warmUpTicks` ticks (first vision sample, initial trajectory).
  void start(int warmUpTicks = 0) noexcept;
  /// One tick, then the cell's period under `faults`.
  TickReport tick(const sim::SimFaults& faults = {}, const TickTiming& timing = {}) noexcept;
  /// The cell's period alone: after loop().tick() and a look at the world as the tick saw
  /// it (isc-sim), or for a period the firmware's process stalled through.
  void advanceCell(const sim::SimFaults& faults = {}) noexcept { cell_.advance(faults); }

  FirmwareLoop& loop() noexcept { return loop_; }
  const FirmwareLoop& loop() const noexcept { return loop_; }
  sim::SimCell& cell() noexcept { return cell_; }
  const sim::SimCell& cell() const noexcept { return cell_; }
  const SystemConfig& config() const noexcept { return config_; }

 private:
  SystemConfig config_;
  sim::SimCell cell_;
  std::vector<unsigned char> ringMemory_;
  TelemetryWriter telemetry_;
  FirmwareLoop loop_;
};

}  // namespace isc
