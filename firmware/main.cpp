// isc-firmware: the controller firmware of the teleoperation PC.
//   isc-firmware [--config FILE] [--duration S]
// Without --config it runs the embedded default (config/sim.toml: simulated devices).
// SIGINT/SIGTERM and the end of --duration stop it through the stop sequence, tick by
// tick: quick stop acknowledged by the drives (or a bounded wait), then disable, force
// zeroed all along; a tick-statistics line is printed at exit. Exit codes: --help.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>

#include "drivers/common/shared_memory.hpp"
#include "firmware/config/config_reference.hpp"
#include "firmware/config/system_config.hpp"
#include "firmware/device_set.hpp"
#include "firmware/hardware_devices.hpp"
#include "firmware/loop/firmware_loop.hpp"
#include "firmware/runtime/housekeeper.hpp"
#include "firmware/runtime/periodic_runner.hpp"
#include "firmware/runtime/provenance.hpp"
#include "firmware/runtime/realtime.hpp"
#include "tools/common/command_line.hpp"

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop.store(true); }

constexpr int kExitSafetyStop = 3;  ///< the run ended in a latched safety stop
constexpr int kExitPeriod = 4;      ///< the loop could not hold its period (the time supervision stopped it)

const char* const kFooter =
    "Exit codes: 0 stopped cleanly (signal or --duration); 1 start-up failed (config, device, real-time\n"
    "set-up; reason on stderr), the drives did not acknowledge the stop, or a candump log could not be\n"
    "written; 2 bad arguments; 3 the run\n"
    "ended in a latched safety stop (its cause on stderr); 4 the loop could not hold its period (a\n"
    "deadline-miss or stall stop).";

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
  bool reference = false;
  app.add_flag("--config-reference", reference,
               "Print every declared configuration parameter (key, type, unit, range, default, meaning) as a "
               "Markdown table, and exit (docs/configuration.md)");
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;
  if (reference) {
    std::fputs(isc::configurationReference().c_str(), stdout);
    return std::fflush(stdout) == 0 && !std::ferror(stdout) ? 0 : 1;
  }

  try {
    const isc::SystemConfig config = configPath.empty() ? isc::defaultSystemConfig() : isc::loadSystemConfig(configPath);
    const isc::Provenance provenance = isc::makeProvenance(config.sourceText, {});
    std::printf("isc-firmware: isc %s, commit %s, for %s, config %s (sha256 %s), hal = \"%s\", started %s\n",
                provenance.iscVersion.c_str(), provenance.gitCommit.c_str(),
                provenance.cpuLevel.empty() ? "the compiler's default CPU level" : provenance.cpuLevel.c_str(),
                config.file.c_str(),
                provenance.systemConfigSha256.c_str(), config.hal.c_str(), provenance.startedUtc.c_str());
    std::fflush(stdout);
    const bool onCell = config.hal == "hardware";
    const std::unique_ptr<isc::DeviceSet> deviceSet = isc::openDevices(config);
    const isc::Devices devices = deviceSet->devices();

    isc::drivers::SharedMemorySegment segment;
    std::optional<isc::TelemetryWriter> telemetry;
    if (config.telemetry.enabled) {
      const auto capacity = static_cast<std::uint32_t>(config.telemetry.blackBoxSeconds / config.controller.period);
      const std::size_t bytes = isc::telemetryRingBytes(capacity);
      const gid_t group = config.telemetry.shmGroup.empty()
                              ? static_cast<gid_t>(-1)
                              : isc::resolveGroup(config.telemetry.shmGroup, "telemetry.shm_group");
      try {
        segment = isc::drivers::SharedMemorySegment::create(config.telemetry.shmName, bytes, config.telemetry.shmMode,
                                                            group);
      } catch (const isc::drivers::SharedMemoryNoSpace& e) {
        // Only a ring that does not fit is the black box's size problem.
        throw std::runtime_error(config.file + ": telemetry.black_box_s = " +
                                 std::to_string(config.telemetry.blackBoxSeconds) + " needs a " +
                                 std::to_string(bytes >> 20) + " MiB ring: " + e.what());
      } catch (const std::exception& e) {
        // Anything else (the group refused, the name, the mapping) as it is, with its errno.
        throw std::runtime_error(config.file + ": the telemetry ring (telemetry.shm_name, shm_mode, shm_group): " +
                                 e.what());
      }
      telemetry.emplace(segment.data(), capacity, segment.truncatedFlag());
    }
    isc::FirmwareLoop loop(config, devices, telemetry ? &*telemetry : nullptr);

    // The housekeeping thread starts before this thread turns real-time: it keeps the
    // ordinary scheduling class, and stays off the loop's CPU.
    std::atomic<std::uint64_t> progress{0};
    isc::Housekeeper housekeeper(progress, [&deviceSet] { return deviceSet->maintain(); },
                                 config.realtime.enabled ? config.realtime.cpu : -1);
    const bool refusalIsError = onCell && config.realtime.enabled && !config.realtime.allowRefused;
    for (const std::string& w : isc::enterRealtime(config.realtime, refusalIsError)) {
      std::fprintf(stderr, "isc-firmware: warning: %s\n", w.c_str());
    }
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);

    const double period = config.controller.period;
    const auto periodNs = static_cast<std::int64_t>(period * 1e9 + 0.5);
    const auto maxTicks = duration > 0.0 ? static_cast<std::uint64_t>(duration / period + 0.5) : 0;
    // The stop sequence's own waits are bounded; this bounds the shutdown once more, so a
    // process asked to stop always ends.
    const auto shutdownBound =
        static_cast<std::uint64_t>((config.safety.stop.quickStop + config.safety.stop.disable) / period) + 100;
    isc::PeriodicRunner runner(periodNs);
    std::uint64_t stops = 0;
    std::uint64_t shutdownTicks = 0;
    bool shuttingDown = false;
    loop.start();
    isc::service::ready();
    const isc::RunnerStatistics stats = runner.run([&](const isc::TickTiming& timing) {
      if (!shuttingDown && (g_stop.load(std::memory_order_relaxed) || (maxTicks > 0 && loop.ticks() >= maxTicks))) {
        shuttingDown = true;
        loop.requestShutdown();
        housekeeper.shuttingDown();
      }
      const isc::TickReport r = loop.tick(timing);
      progress.store(r.tick + 1, std::memory_order_relaxed);
      stops += r.safetyStopFired ? 1 : 0;
      deviceSet->afterTick();
      if (!shuttingDown) return true;
      return !loop.shutdownComplete() && ++shutdownTicks < shutdownBound;
    });
    loop.finish();
    segment.unlink();
    const std::string unwritten = deviceSet->finish();  // the candump logs, kept in memory during the run
    if (!unwritten.empty()) std::fprintf(stderr, "isc-firmware: %s\n", unwritten.c_str());
    const isc::SafetySupervisor& safety = loop.safety();
    std::printf(
        "isc-firmware: %llu ticks, %llu deadline misses, %llu missed periods, compute mean %.1f us max %.1f us, "
        "wake-up latency max %.1f us, %llu safety stops, %d faults logged, %llu write failures\n",
        static_cast<unsigned long long>(stats.ticks), static_cast<unsigned long long>(stats.deadlineMisses),
        static_cast<unsigned long long>(stats.skippedSlots),
        stats.ticks ? stats.sumComputeNs / static_cast<double>(stats.ticks) / 1e3 : 0.0,
        static_cast<double>(stats.maxComputeNs) / 1e3, static_cast<double>(stats.maxWakeupLatencyNs) / 1e3,
        static_cast<unsigned long long>(stops), safety.faultCount(),
        static_cast<unsigned long long>(loop.writeFailures()));
    if (const std::string links = deviceSet->linkReport(); !links.empty()) std::printf("isc-firmware: %s\n", links.c_str());
    if (safety.faultCount() > 0) {
      std::string log;
      for (int i = 0; i < safety.faultCount() - safety.droppedFaults(); ++i) {
        char entry[64];
        std::snprintf(entry, sizeof entry, "%s%s at %.3f s", log.empty() ? "" : ", ", isc::faultName(safety.fault(i).code),
                      safety.fault(i).t);
        log += entry;
      }
      std::fprintf(stderr, "isc-firmware: faults: %s%s\n", log.c_str(),
                   safety.droppedFaults() > 0 ? " (older ones dropped)" : "");
    }
    if (!unwritten.empty()) return isc::cli::kExitFailure;
    if (!loop.shutdownComplete()) {
      std::fprintf(stderr, "isc-firmware: the drives did not acknowledge the stop within %llu ticks\n",
                   static_cast<unsigned long long>(shutdownBound));
      return isc::cli::kExitFailure;
    }
    if (safety.everRaised(isc::FaultCode::kDeadlineMisses) || safety.everRaised(isc::FaultCode::kLoopStall)) {
      std::fprintf(stderr, "isc-firmware: the loop could not hold its %.0f us period (%s stop)\n", period * 1e6,
                   safety.everRaised(isc::FaultCode::kLoopStall) ? "stall" : "deadline-miss");
      return kExitPeriod;
    }
    if (safety.state() == isc::SafetyState::kSafeStop) {
      std::fprintf(stderr, "isc-firmware: ended in a latched safety stop: %s\n", isc::faultName(safety.latchedCause()));
      return kExitSafetyStop;
    }
    return isc::cli::kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-firmware: %s\n", e.what());
    return isc::cli::kExitFailure;
  }
}
