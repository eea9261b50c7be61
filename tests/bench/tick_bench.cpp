// One full tick of the firmware (read, checks, control step, guard, write, telemetry)
// with the simulated devices of the embedded default configuration, and the cell's step.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "firmware/loop/firmware_loop.hpp"
#include "firmware/sim_setup.hpp"

namespace isc {
namespace {

struct ReshapingHand : sim::HandScript {
  MasterVector target(double t) const noexcept override {
    MasterVector y;
    y << 0.03 * std::sin(0.3 * t), 0.03 * std::sin(0.2 * t + 1.0), 0.02 * std::sin(0.1 * t), 0.3;
    return y;
  }
};

void BM_Tick(benchmark::State& state) {
  SystemConfig config = defaultSystemConfig();
  config.telemetry.enabled = false;
  ReshapingHand hand;
  sim::SimCell cell(simCellParameters(config), hand);
  std::vector<unsigned char> ring(telemetryRingBytes(1024));
  TelemetryWriter telemetry(ring.data(), 1024);
  FirmwareLoop loop(config, cell.devices(), &telemetry);
  loop.start();
  for (int k = 0; k < 500; ++k) {  // past start-up: vision seen, trajectory planned
    loop.tick();
    cell.advance(sim::SimFaults{});
  }
  for (auto _ : state) {
    const TickReport r = loop.tick();
    benchmark::DoNotOptimize(r);
    cell.advance(sim::SimFaults{});
  }
}
BENCHMARK(BM_Tick)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace isc
