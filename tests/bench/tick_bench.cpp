// One full tick of the firmware (read, checks, control step, guard, write, telemetry)
// with the simulated devices of the embedded default configuration, and the cell's step,
// under the busy operator (sim::busyHand).
#include <benchmark/benchmark.h>

#include "drivers/sim/sine_hand.hpp"
#include "firmware/simulated_loop.hpp"

namespace isc {
namespace {

void BM_Tick(benchmark::State& state) {
  SystemConfig config = defaultSystemConfig();
  const sim::SineHand hand = sim::busyHand(config.sim.deviceTravel);
  SimulatedLoop sim(config, hand, 1024);
  sim.start(500);  // past start-up: vision seen, trajectory planned
  for (auto _ : state) {
    const TickReport r = sim.tick();
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Tick)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace isc
