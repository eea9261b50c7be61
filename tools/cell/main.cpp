// isc-cell --config FILE [--scenario FILE] [--out DIR] [--duration S]
// The physical cell, simulated, in its own process (docs/bench.md): plays every device of
// the cell config's [hardware] on the wire, in real time, against an isc-firmware running
// the same config (hal = "hardware"): the Virtuose gateway, both arms' drives (CiA 402 over
// CAN over UDP or SocketCAN, or the joint UDP bridge), the camera's vision segment.
#include <time.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <algorithm>
#include <cmath>
#include <exception>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "drivers/clock/monotonic_clock.hpp"
#include "drivers/sim/bench_cell.hpp"
#include "firmware/config/config_error.hpp"
#include "firmware/config/system_config.hpp"
#include "firmware/sim_setup.hpp"
#include "tools/cell/cell_setup.hpp"
#include "tools/common/command_line.hpp"
#include "tools/sim/scenario.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

timespec add(timespec t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
  return t;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The cell simulated on the wire: every device of the config's [hardware], in real time."};
  isc::cli::configure(
      app, "isc-cell",
      "Writes DIR/cell_events.jsonl ({\"t\", \"device\", \"event\"} per line, t in s since the start on\n"
      "CLOCK_MONOTONIC) and DIR/cell.csv (true joints of both arms and the device state, every period).\n"
      "Runs until --duration (default: the scenario's duration_s, without one until SIGTERM/SIGINT).\n"
      "Exit codes: 0 ran and wrote everything; 1 a device end could not be opened or a write failed;\n"
      "2 bad arguments, a bad config or scenario (the key named).");
  std::string configPath;
  std::string scenarioPath;
  std::string out;
  double duration = 0.0;
  app.add_option("--config", configPath, "The cell config the firmware runs (hal = \"hardware\")")->required();
  app.add_option("--scenario", scenarioPath, "A scenario: initial state, [[hand]] windows, [[fault]] entries");
  app.add_option("--out", out, "Directory for cell_events.jsonl and cell.csv (created)");
  app.add_option("--duration", duration, "Seconds to run")->check(isc::cli::positive());
  std::string sceneTruth;
  app.add_option("--scene-truth", sceneTruth,
                 "Publish the camera's view to this scene truth segment (e.g. /isc_scene_truth) instead of the\n"
                 "vision segment: a vision process of its own (isc-vision-sim --scene, isc-visp-tracker\n"
                 "--source sim:) is then the firmware's vision writer");
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;

  isc::sim::BenchCellConfig bench;
  double approachDistance = 0.0;
  try {
    const isc::SystemConfig config = isc::loadSystemConfig(configPath);
    std::optional<isc::Scenario> scenario;
    if (!scenarioPath.empty()) scenario = isc::loadScenario(scenarioPath);
    bench = isc::benchCellConfig(config, scenario ? &*scenario : nullptr);
    if (duration == 0.0 && scenario) duration = scenario->duration;
    approachDistance = config.controller.trajectory.approachDistance;
  } catch (const isc::ConfigError& e) {
    std::fprintf(stderr, "isc-cell: %s\n", e.what());
    return isc::cli::kExitUsage;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-cell: %s\n", e.what());
    return isc::cli::kExitUsage;
  }
  bench.outDir = out;
  bench.sceneTruthShm = sceneTruth;

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);

  isc::drivers::MonotonicClock clock;
  const double start = clock.now();
  timespec next{};
  clock_gettime(CLOCK_MONOTONIC, &next);
  try {
    isc::sim::BenchCell cell(bench, clock, start);
    char started[64];
    std::snprintf(started, sizeof started, "started at CLOCK_MONOTONIC %.6f s", start);
    cell.event(0.0, "cell", started);  // t = 0 on the clock others read (tools/run-bench aligns to it)
    if (!cell.flush()) {
      std::fprintf(stderr, "isc-cell: %s\n", cell.error().c_str());
      return isc::cli::kExitFailure;
    }
    const double period = bench.cell.period;
    const long periodNs = static_cast<long>(period * 1e9 + 0.5);
    long done = 0;
    long dropped = 0;
    constexpr long kMaxCatchUp = 100;  // periods per wake-up; beyond, the world is held back (recorded)
    int flushCountdown = 0;
    while (g_stop == 0) {
      const double t = clock.now() - start;
      if (duration > 0.0 && t >= duration) break;
      long due = static_cast<long>(t / period) + 1 - done - dropped;
      if (due > kMaxCatchUp) {
        cell.event(t, "cell", "late: " + std::to_string(due - kMaxCatchUp) + " periods not simulated");
        dropped += due - kMaxCatchUp;
        due = kMaxCatchUp;
      }
      if (due > 0) {
        if (!cell.tick(t, static_cast<int>(due))) break;
        done += due;
      }
      if (++flushCountdown >= 100) {  // a tenth of a second at most in the buffers
        flushCountdown = 0;
        if (!cell.flush()) break;
      }
      next = add(next, periodNs);
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      if (now.tv_sec > next.tv_sec || (now.tv_sec == next.tv_sec && now.tv_nsec > next.tv_nsec)) next = now;
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR && g_stop == 0) {
      }
    }
    cell.event(clock.now() - start, "cell", g_stop != 0 ? "stopped by signal" : "stopped");
    if (!cell.flush() || !cell.error().empty()) {
      std::fprintf(stderr, "isc-cell: %s\n", cell.error().c_str());
      return isc::cli::kExitFailure;
    }
    if (!out.empty()) {
      // The truth at the end, for tools/run-bench's summary.json (isc-sim's keys).
      const isc::sim::BenchCell::Truth truth = cell.truth();
      const isc::Vec3 toObject = truth.object.p - truth.gripper.p;
      nlohmann::json j;
      j["final_distance_error_m"] = std::fabs(toObject.norm() - approachDistance);
      j["final_pointing_error_rad"] =
          std::acos(std::clamp(truth.gripper.R.col(2).dot(toObject.normalized()), -1.0, 1.0));
      j["energy_to_operator_J"] = truth.actuatorWork;
      j["energy_dissipated_J"] = truth.dissipated;
      j["object_position_m"] = {truth.object.p.x(), truth.object.p.y(), truth.object.p.z()};
      j["approach_distance_m"] = approachDistance;
      j["simulated_s"] = truth.time;
      j["periods_simulated"] = done;
      j["periods_dropped"] = dropped;
      // Where the coupling ran (isc-sim's summary key) and what the wire did to the haptic link.
      j["haptic_coupling"] = truth.couplingAtDevice ? "device" : "firmware";
      j["haptic_commands_lost_on_wire"] = truth.commandsLostOnWire;
      j["haptic_states_lost_on_wire"] = truth.statesLostOnWire;
      j["haptic_commands_refused"] = truth.commandsRefused;
      j["haptic_max_round_trip_ms"] = truth.maxRoundTrip >= 0.0 ? nlohmann::json(truth.maxRoundTrip * 1e3) : nlohmann::json();
      std::ofstream f(out + "/cell_summary.json");
      f << j.dump(2) << "\n";
      if (!f.good()) {
        std::fprintf(stderr, "isc-cell: %s/cell_summary.json: write failed\n", out.c_str());
        return isc::cli::kExitFailure;
      }
    }
    std::printf("isc-cell: %ld periods simulated, %ld dropped, %llu events\n", done, dropped,
                static_cast<unsigned long long>(cell.eventsWritten()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-cell: %s\n", e.what());
    return isc::cli::kExitFailure;
  }
  return isc::cli::kExitOk;
}
