// isc-firmware: the controller firmware of the teleoperation PC.
//   isc-firmware [--config FILE] [--duration S]
// Without --config it runs the embedded default (config/sim.toml: simulated devices).
// SIGINT/SIGTERM stop it cleanly: force zeroed, drives stopped and disabled, telemetry
// flushed; a tick-statistics line is printed at exit.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "firmware/config/system_config.hpp"
#include "firmware/hardware_devices.hpp"
#include "firmware/loop/firmware_loop.hpp"
#include "firmware/runtime/periodic_runner.hpp"
#include "firmware/runtime/realtime.hpp"
#include "firmware/sim/sim_cell.hpp"
#include "firmware/telemetry/shared_memory.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

const char* const kUsage =
    "usage: isc-firmware [--config FILE] [--duration S]\n"
    "  --config    system configuration (TOML); default: the embedded config/sim.toml\n"
    "  --duration  stop after S seconds\n";

/// The simulated operator of `hal = "sim"`: holds the deadman, leaves the handle at rest.
struct RestingHand : isc::HandScript {
  isc::MasterVector target(double) const noexcept override { return isc::MasterVector::Zero(); }
};

}  // namespace

int main(int argc, char** argv) {
  std::optional<std::string> configPath;
  double duration = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--config" || a == "--duration") && i + 1 >= argc) {
      std::fprintf(stderr, "isc-firmware: %s needs a value\n%s", a.c_str(), kUsage);
      return 2;
    }
    if (a == "--config") {
      configPath = argv[++i];
    } else if (a == "--duration") {
      char* end = nullptr;
      duration = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(duration > 0.0)) {
        std::fprintf(stderr, "isc-firmware: --duration must be a positive number of seconds\n");
        return 2;
      }
    } else if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "isc-firmware: unknown argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }

  try {
    const isc::SystemConfig config = configPath ? isc::loadSystemConfig(*configPath) : isc::defaultSystemConfig();
    RestingHand hand;
    std::unique_ptr<isc::SimCell> cell;
    std::unique_ptr<isc::HardwareDevices> hardware;
    if (config.hal == "sim") {
      cell = std::make_unique<isc::SimCell>(config, hand);
    } else {
      hardware = std::make_unique<isc::HardwareDevices>(config.hardware);
    }
    const isc::Devices devices = cell ? cell->devices() : hardware->devices();

    isc::SharedMemorySegment segment;
    std::optional<isc::TelemetryWriter> telemetry;
    if (config.telemetry.enabled) {
      const auto capacity = static_cast<std::uint32_t>(config.telemetry.blackBoxSeconds / config.controller.period);
      segment = isc::SharedMemorySegment::create(config.telemetry.shmName, isc::telemetryRingBytes(capacity),
                                                 config.telemetry.shmMode);
      telemetry.emplace(segment.data(), capacity);
    }
    isc::FirmwareLoop loop(config, devices, telemetry ? &*telemetry : nullptr);

    for (const std::string& w : isc::enterRealtime(config.realtime)) {
      std::fprintf(stderr, "isc-firmware: warning: %s\n", w.c_str());
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);

    const auto periodNs = static_cast<std::int64_t>(config.controller.period * 1e9 + 0.5);
    const auto maxTicks = duration > 0.0 ? static_cast<std::uint64_t>(duration / config.controller.period + 0.5) : 0;
    isc::PeriodicRunner runner(periodNs, g_stop);
    isc::SimFaults noFaults;
    std::uint64_t stops = 0;
    loop.start();
    const isc::RunnerStatistics stats = runner.run(
        [&](int misses) {
          const isc::TickReport r = loop.tick(misses);
          stops += r.safetyStopFired ? 1 : 0;
          if (cell) cell->advance(noFaults);
          return true;
        },
        maxTicks);
    loop.stop();
    segment.unlink();
    std::printf(
        "isc-firmware: %llu ticks, %llu deadline misses, compute mean %.1f us max %.1f us, wake-up latency max "
        "%.1f us, %llu safety stops, %d faults logged\n",
        static_cast<unsigned long long>(stats.ticks), static_cast<unsigned long long>(stats.deadlineMisses),
        stats.ticks ? stats.sumComputeNs / static_cast<double>(stats.ticks) / 1e3 : 0.0,
        static_cast<double>(stats.maxComputeNs) / 1e3, static_cast<double>(stats.maxWakeupLatencyNs) / 1e3,
        static_cast<unsigned long long>(stops), loop.safety().faultCount());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-firmware: %s\n", e.what());
    return 1;
  }
}
