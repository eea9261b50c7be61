// isc-firmware: the controller firmware of the teleoperation PC.
//   isc-firmware [--config FILE] [--duration S]
// Without --config it runs the embedded default (config/sim.toml: simulated devices).
// SIGINT/SIGTERM stop it cleanly: force zeroed, drives stopped and disabled, telemetry
// flushed; a tick-statistics line is printed at exit. Exit codes: --help.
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
#include "firmware/runtime/provenance.hpp"
#include "firmware/runtime/realtime.hpp"
#include "firmware/sim/sim_cell.hpp"
#include "firmware/telemetry/shared_memory.hpp"
#include "tools/common/command_line.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

constexpr int kExitSafetyStop = 3;  ///< the run ended in a latched safety stop
constexpr int kExitPeriod = 4;      ///< the loop could not hold its period (the time supervision stopped it)

const char* const kFooter =
    "Exit codes: 0 stopped cleanly (signal or --duration); 1 start-up failed (config, device, real-time\n"
    "set-up; reason on stderr); 2 bad arguments; 3 the run ended in a latched safety stop (its cause on\n"
    "stderr); 4 the loop could not hold its period (deadline-miss stop).";

/// The simulated operator of `hal = "sim"`: holds the deadman, leaves the handle at rest.
struct RestingHand : isc::HandScript {
  isc::MasterVector target(double) const noexcept override { return isc::MasterVector::Zero(); }
};

/// Whether the time supervision ever stopped the loop during the run.
bool periodLost(const isc::SafetySupervisor& safety) {
  for (int i = 0; i < safety.faultCount() - safety.droppedFaults(); ++i) {
    if (safety.fault(i).code == isc::FaultCode::kDeadlineMisses) return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The controller firmware of the teleoperation PC: one deterministic 1 kHz loop."};
  isc::cli::configure(app, "isc-firmware", kFooter);
  std::string configPath;
  double duration = 0.0;
  app.add_option("--config", configPath, "System configuration (TOML); default: the embedded config/sim.toml")
      ->check(CLI::ExistingPath);
  app.add_option("--duration", duration, "Stop after S seconds (default: until SIGINT/SIGTERM)")
      ->check(isc::cli::positive());
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;

  try {
    const isc::SystemConfig config = configPath.empty() ? isc::defaultSystemConfig() : isc::loadSystemConfig(configPath);
    const isc::Provenance provenance = isc::makeProvenance(config.sourceText, {});
    std::printf("isc-firmware: isc %s, commit %s, config %s (sha256 %s), hal = \"%s\", started %s\n",
                provenance.iscVersion.c_str(), provenance.gitCommit.c_str(), config.file.c_str(),
                provenance.systemConfigSha256.c_str(), config.hal.c_str(), provenance.startedUtc.c_str());
    std::fflush(stdout);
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
    const isc::SafetySupervisor& safety = loop.safety();
    std::printf(
        "isc-firmware: %llu ticks, %llu deadline misses, compute mean %.1f us max %.1f us, wake-up latency max "
        "%.1f us, %llu safety stops, %d faults logged\n",
        static_cast<unsigned long long>(stats.ticks), static_cast<unsigned long long>(stats.deadlineMisses),
        stats.ticks ? stats.sumComputeNs / static_cast<double>(stats.ticks) / 1e3 : 0.0,
        static_cast<double>(stats.maxComputeNs) / 1e3, static_cast<double>(stats.maxWakeupLatencyNs) / 1e3,
        static_cast<unsigned long long>(stops), safety.faultCount());
    if (periodLost(safety)) {
      std::fprintf(stderr, "isc-firmware: the loop could not hold its %.0f us period (deadline-miss stop)\n",
                   config.controller.period * 1e6);
      return kExitPeriod;
    }
    if (safety.state() == isc::SafetyState::kSafeStop) {
      std::fprintf(stderr, "isc-firmware: ended in a latched safety stop: %s\n", isc::faultName(safety.activeFault()));
      return kExitSafetyStop;
    }
    return isc::cli::kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-firmware: %s\n", e.what());
    return isc::cli::kExitFailure;
  }
}
