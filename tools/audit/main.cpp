// isc-audit [--config FILE] [--ticks N] [--realtime | --fast] [--worst-case] [--json] [--period-us N] [--no-gate]
// Runs the firmware's own tick (same code, same config) against the simulated devices and
// reports per-phase and whole-tick compute time (min, median, p99, p99.9, max), wake-up
// latency (real-time mode), deadline misses, heap allocations and page faults inside the
// loop, the stack high-water mark, and the worst tick's phase breakdown. docs/timing.md.
// Exits 1 when an audited goal fails (allocations, page faults, deadline misses), unless --no-gate.
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "firmware/config/system_config.hpp"
#include "firmware/loop/firmware_loop.hpp"
#include "firmware/runtime/periodic_runner.hpp"
#include "firmware/runtime/realtime.hpp"
#include "drivers/sim/sine_hand.hpp"
#include "firmware/simulated_loop.hpp"
#include "tools/common/command_line.hpp"
#include "tools/common/heap_counter.hpp"

namespace {

const char* const kFooter =
    "Exit codes: 0 every audited goal met (0 heap allocations, 0 page faults, 0 deadline misses and\n"
    "0 missed periods in the loop); 1 a goal failed (named on stderr; --no-gate reports without failing) or the run failed;\n"
    "2 bad arguments. In --fast mode a deadline miss is a tick whose compute exceeded the period.";

/// Every cost active: wide joint-limit bands, a singularity threshold above the
/// configurations reached, a safety distance larger than the cell.
void makeWorstCase(isc::SystemConfig& c) {
  isc::ControllerConfig& cc = c.controller;
  cc.costs.joint_limits.q_th = isc::JointVector::Constant(1.5);
  cc.costs.singularity.epsilon = 0.2;
  cc.costs.singularity.w_min = 1e-4;
  cc.costs.collision.d_safe = 2.0;
  // S = 64 samples; the share per tick stays the configured one (the documented spread).
  cc.corrector.samples = isc::kMaxSamples;
  cc.trajectory.controlPointCount = 10;
  cc.trajectory.operatorGains = isc::TrajectoryParameters::linearGains(10);
  // Hold-threshold above any correction: motion along the path goes on too.
  cc.trajectory.correctionHoldThreshold = 1e9;
  // Widen the camera arm's limits check band so IBVS's null-space term is active.
  cc.cameraServo.jointLimitBand = 2.5;
}

struct Stats {
  double min = 0, median = 0, p99 = 0, p999 = 0, max = 0;
};

Stats statsOf(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]; };
  s.min = v.front();
  s.median = at(0.5);
  s.p99 = at(0.99);
  s.p999 = at(0.999);
  s.max = v.back();
  return s;
}

nlohmann::ordered_json json(const Stats& s) {
  return {{"min", s.min}, {"median", s.median}, {"p99", s.p99}, {"p999", s.p999}, {"max", s.max}};
}

long pageFaults() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_minflt + u.ru_majflt;
}

constexpr std::size_t kStackProbe = 256 * 1024;
constexpr unsigned char kPaint = 0xA5;

/// Paints the stack below the caller, so measureStack() can find how deep the loop went.
[[gnu::noinline]] void paintStack() {
  unsigned char region[kStackProbe];
  std::memset(region, kPaint, sizeof region);
  asm volatile("" : : "r"(region) : "memory");
}

/// Bytes of the painted region the loop overwrote (a lower bound of its stack use
/// beyond the caller's frame). Reads the dead region on purpose.
[[gnu::noinline]] std::size_t measureStack() {
  unsigned char region[kStackProbe];
  asm volatile("" : : "r"(region) : "memory");
  std::size_t untouched = 0;
  while (untouched < kStackProbe && region[untouched] == kPaint) ++untouched;
  return kStackProbe - untouched;
}

std::string joined(const std::vector<std::string>& items) {
  std::string s;
  for (const std::string& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Timing audit: the firmware's own tick against the simulated devices, phase by phase."};
  isc::cli::configure(app, "isc-audit", kFooter);
  std::string configPath;
  long long ticks = 100000;
  bool realtime = false, fast = false, worst = false, asJson = false, noGate = false;
  long long periodUs = 0;  // 0: the config's
  app.add_option("--config", configPath, "System configuration (default: the embedded config/sim.toml)")
      ->check(CLI::ExistingFile);
  app.add_option("--ticks", ticks, "Ticks to run (default 100000)")->check(isc::cli::atLeast(1));
  auto* realtimeFlag = app.add_flag("--realtime", realtime, "One tick per period on clock_nanosleep, SCHED_FIFO when permitted");
  app.add_flag("--fast", fast, "Back to back, as fast as possible (default)")->excludes(realtimeFlag);
  app.add_flag("--worst-case", worst,
               "Every cost active at once: joint-limit and singularity bands and obstacles reached along the "
               "whole trajectory");
  app.add_flag("--json", asJson, "Machine-readable report");
  app.add_option("--period-us", periodUs,
                 "Loop period instead of the config's (100..10000 us; 250 = 4 kHz): the real-time period, and "
                 "what a fast-mode tick must fit in")
      ->check(CLI::Range(100LL, 10000LL));
  app.add_flag("--no-gate", noGate, "Report only: exit 0 even when an audited goal fails");
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;

  try {
    isc::SystemConfig config = configPath.empty() ? isc::defaultSystemConfig() : isc::loadSystemConfig(configPath);
    if (worst) makeWorstCase(config);
    if (periodUs > 0) {
      // As if the config said period_s (same range); PSPM is sampled at it (SharedController).
      config.controller.period = static_cast<double>(periodUs) * 1e-6;
    }
    const isc::sim::SineHand hand = isc::sim::busyHand(config.sim.deviceTravel);
    // The telemetry phase writes a real ring (in process memory).
    isc::SimulatedLoop sim(config, hand, 4096, isc::monotonicNanoseconds);
    isc::FirmwareLoop& loop = sim.loop();
    std::vector<std::string> warnings;
    if (realtime) {
      isc::RealtimeConfig rt = config.realtime;
      rt.enabled = true;
      rt.requirePreemptRt = false;
      warnings = isc::enterRealtime(rt);
    } else {
      isc::flushDenormals();
    }
    const auto n = static_cast<std::size_t>(ticks);
    std::vector<double> total(n), wake;
    std::vector<std::array<std::int64_t, isc::kTickPhases>> phases(n);
    if (realtime) wake.resize(n);
    // Start-up: a few ticks before measuring (first vision sample, initial trajectory).
    sim.start(200);
    // The runner's callbacks are built before counting: std::function may allocate.
    std::size_t k = 0;
    const isc::PeriodicRunner::Tick tickOnce = [&](const isc::TickTiming& timing) {
      sim.tick({}, timing);
      return k + 1 < n;  // k counts the ticks recorded so far (the timing callback advances it)
    };
    const isc::PeriodicRunner::Timing record = [&](std::int64_t latency, std::int64_t) {
      total[k] = static_cast<double>(loop.phases().total()) / 1e3;
      phases[k] = loop.phases().durations();
      wake[k] = static_cast<double>(latency) / 1e3;
      ++k;
    };
    const auto period = static_cast<std::int64_t>(config.controller.period * 1e9 + 0.5);
    isc::PeriodicRunner runner(period);
    paintStack();
    const unsigned long long alloc0 = isc::heap::allocations();
    const long faults0 = pageFaults();
    std::uint64_t misses = 0;
    std::uint64_t missedPeriods = 0;  // periods with no tick at all (a stopped or preempted process)
    if (realtime) {
      const isc::RunnerStatistics s = runner.run(tickOnce, record);
      misses = s.deadlineMisses;
      missedPeriods = s.skippedSlots;
    } else {
      for (; k < n; ++k) {
        sim.tick();
        total[k] = static_cast<double>(loop.phases().total()) / 1e3;
        phases[k] = loop.phases().durations();
      }
      const double budgetUs = config.controller.period * 1e6;
      misses = static_cast<std::uint64_t>(std::count_if(total.begin(), total.end(), [&](double t) { return t > budgetUs; }));
    }
    const unsigned long long allocations = isc::heap::allocations() - alloc0;
    const long faults = pageFaults() - faults0;
    const std::size_t stack = measureStack();
    total.resize(k);

    std::vector<std::string> failedGoals;
    if (allocations > 0) failedGoals.push_back(std::to_string(allocations) + " heap allocations");
    if (faults > 0) failedGoals.push_back(std::to_string(faults) + " page faults");
    if (misses > 0) failedGoals.push_back(std::to_string(misses) + " deadline misses");
    // A period in which no tick ran missed its deadline as surely as a late tick did.
    if (missedPeriods > 0) failedGoals.push_back(std::to_string(missedPeriods) + " missed periods");
    const bool goalsMet = failedGoals.empty();

    const Stats tickStats = statsOf(total);
    const Stats wakeStats = statsOf(wake);
    const std::size_t worstTick =
        static_cast<std::size_t>(std::max_element(total.begin(), total.end()) - total.begin());
    std::vector<Stats> phaseStats;
    for (int p = 0; p < isc::kTickPhases; ++p) {
      std::vector<double> v(k);
      for (std::size_t i = 0; i < k; ++i) v[i] = static_cast<double>(phases[i][static_cast<std::size_t>(p)]) / 1e3;
      phaseStats.push_back(statsOf(v));
    }
    if (asJson) {
      nlohmann::ordered_json report;
      report["mode"] = realtime ? "realtime" : "fast";
      report["worst_case"] = worst;
      report["period_us"] = config.controller.period * 1e6;
      report["ticks"] = k;
      report["tick_us"] = json(tickStats);
      // Back to back nothing wakes up: null, not a measured-looking zero.
      report["wakeup_latency_us"] =
          realtime ? nlohmann::ordered_json{{"median", wakeStats.median}, {"p99", wakeStats.p99}, {"max", wakeStats.max}}
                   : nlohmann::ordered_json(nullptr);
      report["deadline_misses"] = misses;
      report["missed_periods"] = realtime ? nlohmann::ordered_json(missedPeriods) : nlohmann::ordered_json(nullptr);
      report["heap_allocations"] = allocations;
      report["page_faults"] = faults;
      report["stack_high_water_bytes"] = stack;
      nlohmann::ordered_json phaseJson;
      nlohmann::ordered_json worstPhases;
      for (int p = 0; p < isc::kTickPhases; ++p) {
        const char* name = isc::phaseName(static_cast<isc::TickPhase>(p));
        phaseJson[name] = json(phaseStats[static_cast<std::size_t>(p)]);
        worstPhases[name] = static_cast<double>(phases[worstTick][static_cast<std::size_t>(p)]) / 1e3;
      }
      report["phases"] = std::move(phaseJson);
      report["worst_tick"] = {{"index", worstTick}, {"total_us", total[worstTick]}, {"phases_us", std::move(worstPhases)}};
      report["gate"] = {{"passed", goalsMet}, {"failed", failedGoals}};
      std::printf("%s\n", report.dump(2).c_str());
    } else {
      std::printf("isc-audit: %zu ticks, %s mode, period %.0f us%s\n", k, realtime ? "real-time" : "as-fast-as-possible",
                  config.controller.period * 1e6, worst ? ", worst case (every cost active)" : "");
      for (const std::string& w : warnings) std::printf("  warning: %s\n", w.c_str());
      std::printf("%-22s %9s %9s %9s %9s %9s   (us)\n", "phase", "min", "median", "p99", "p99.9", "max");
      for (int p = 0; p < isc::kTickPhases; ++p) {
        const Stats& s = phaseStats[static_cast<std::size_t>(p)];
        std::printf("%-22s %9.2f %9.2f %9.2f %9.2f %9.2f\n", isc::phaseName(static_cast<isc::TickPhase>(p)), s.min,
                    s.median, s.p99, s.p999, s.max);
      }
      std::printf("%-22s %9.2f %9.2f %9.2f %9.2f %9.2f\n", "TICK", tickStats.min, tickStats.median, tickStats.p99,
                  tickStats.p999, tickStats.max);
      if (realtime) {
        std::printf("wake-up latency        median %.2f  p99 %.2f  max %.2f us\n", wakeStats.median, wakeStats.p99, wakeStats.max);
      }
      std::printf("deadline misses %llu, missed periods %llu, heap allocations %llu, page faults %ld, stack high-water "
                  "%zu bytes\n",
                  static_cast<unsigned long long>(misses), static_cast<unsigned long long>(missedPeriods), allocations,
                  faults, stack);
      std::printf("worst tick #%zu: %.2f us =", worstTick, total[worstTick]);
      for (int p = 0; p < isc::kTickPhases; ++p) {
        std::printf(" %s %.1f", isc::phaseName(static_cast<isc::TickPhase>(p)),
                    static_cast<double>(phases[worstTick][static_cast<std::size_t>(p)]) / 1e3);
      }
      std::printf("\n");
    }
    loop.finish();
    if (!goalsMet) {
      std::fprintf(stderr, "isc-audit: audited goal%s failed: %s%s\n", failedGoals.size() > 1 ? "s" : "",
                   joined(failedGoals).c_str(), noGate ? " (--no-gate: reported only)" : "");
      if (!noGate) return isc::cli::kExitFailure;
    }
    return isc::cli::kExitOk;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-audit: %s\n", e.what());
    return 1;
  }
}
