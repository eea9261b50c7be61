#include "firmware/simulated_loop.hpp"

#include "firmware/sim_setup.hpp"

namespace isc {
namespace {

Devices devicesFor(sim::SimCell& cell, const SimulatedLoop::WrapDevices& wrapDevices) {
  const Devices devices = cell.devices();
  return wrapDevices ? wrapDevices(devices) : devices;
}

std::vector<unsigned char> ringFor(std::uint32_t capacity) {
  return capacity > 0 ? std::vector<unsigned char>(telemetryRingBytes(capacity)) : std::vector<unsigned char>{};
}

}  // namespace

SimulatedLoop::SimulatedLoop(const SystemConfig& config, const sim::HandScript& hand, std::uint32_t telemetryCapacity,
                             PhaseTimer::Clock phaseClock, const WrapDevices& wrapDevices)
    : config_(config),
      cell_(simCellParameters(config_), hand),
      ringMemory_(ringFor(telemetryCapacity)),
      telemetry_(telemetryCapacity > 0 ? TelemetryWriter(ringMemory_.data(), telemetryCapacity) : TelemetryWriter()),
      loop_(config_, devicesFor(cell_, wrapDevices), telemetryCapacity > 0 ? &telemetry_ : nullptr, phaseClock) {}

void SimulatedLoop::start(int warmUpTicks) noexcept {
  loop_.start();
  for (int k = 0; k < warmUpTicks; ++k) tick();
}

TickReport SimulatedLoop::tick(const sim::SimFaults& faults, const TickTiming& timing) noexcept {
  const TickReport report = loop_.tick(timing);
  cell_.advance(faults);
  return report;
}

}  // namespace isc
