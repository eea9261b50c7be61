// isc-record: the non-real-time side of telemetry. Drains the firmware's shared-memory
// ring into a CSV file, and writes the black box (the ring's last seconds) to its own
// file whenever the firmware flags a safety stop. Exits when the firmware stops.
// Every write is checked: a failure names the file and the reason and makes the exit
// code non-zero (docs/telemetry.md).
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "drivers/common/shared_memory.hpp"
#include "firmware/telemetry/telemetry_ring.hpp"
#include "tools/common/command_line.hpp"
#include "tools/common/output_file.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

const char* const kFooter =
    "Exit codes: 0 the firmware stopped (or --duration elapsed) and everything was written; 1 the ring\n"
    "could not be attached, or a write failed (telemetry CSV or black box: the file and the reason on\n"
    "stderr; draining stops at a telemetry write error); 2 bad arguments.";

/// Appends records as CSV lines; false once a write failed (the file holds the reason).
bool writeCsv(isc::tools::OutputFile& f, const isc::TelemetryRecord* records, std::size_t n) {
  char line[isc::kTelemetryCsvLineMax];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t len = isc::formatTelemetryCsv(records[i], line, sizeof line);
    if (len == 0 || !f.write({line, len})) return false;
  }
  return true;
}

bool writeHeader(isc::tools::OutputFile& f) {
  return f.write(isc::telemetryCsvHeader()) && f.write("\n");
}

/// The whole ring to DIR/blackbox-<tick>.csv. Returns false (with the reason on stderr) when
/// it could not be written completely.
bool writeBlackBox(const isc::TelemetryReader& reader, const std::string& dir) {
  std::vector<isc::TelemetryRecord> box(reader.capacity());
  const std::size_t m = reader.snapshot(box.data(), box.size());
  const std::string path = dir + "/blackbox-" + std::to_string(reader.safetyStopTick()) + ".csv";
  try {
    isc::tools::OutputFile f(path);
    const bool written = writeHeader(f) && writeCsv(f, box.data(), m);
    if (!f.close() || !written) {
      std::fprintf(stderr, "isc-record: black box incomplete: %s\n", f.error().c_str());
      return false;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-record: black box not written: %s\n", e.what());
    return false;
  }
  std::fprintf(stderr, "isc-record: safety stop at tick %llu: black box (%zu ticks) in %s\n",
               static_cast<unsigned long long>(reader.safetyStopTick()), m, path.c_str());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Drains the firmware's telemetry ring to CSV; writes a black box on every safety stop."};
  isc::cli::configure(app, "isc-record", kFooter);
  std::string name = "/isc-telemetry", out = "telemetry.csv", blackbox;
  long every = 1;
  double duration = -1.0;
  app.add_option("--name", name, "Telemetry segment (default /isc-telemetry)");
  app.add_option("--out", out, "CSV file (default telemetry.csv); '-' for stdout");
  app.add_option("--every", every, "Keep every N-th tick (default 1)")->check(isc::cli::atLeast(1));
  app.add_option("--blackbox", blackbox, "Directory for black-box dumps on safety stops (default: next to --out)");
  app.add_option("--duration", duration, "Stop after S seconds even if the firmware still runs")
      ->check(isc::cli::positive());
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;
  if (blackbox.empty()) {
    const auto slash = out.find_last_of('/');
    blackbox = slash == std::string::npos ? "." : out.substr(0, slash);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  // The firmware creates the segment, then initialises the ring: wait a little for both.
  isc::drivers::SharedMemorySegment segment;
  isc::TelemetryReader reader;
  std::string problem;
  for (int attempt = 0; attempt < 200; ++attempt) {
    try {
      segment = isc::drivers::SharedMemorySegment::openReadOnly(name);
      const char* why = nullptr;
      if (reader.attach(segment.data(), segment.size(), &why)) {
        problem.clear();
        break;
      }
      problem = name + ": " + why;
    } catch (const std::exception& e) {
      problem = e.what();
    }
    const timespec nap{0, 10'000'000};
    nanosleep(&nap, nullptr);
  }
  if (!problem.empty()) {
    std::fprintf(stderr, "isc-record: %s\n", problem.c_str());
    return isc::cli::kExitFailure;
  }
  try {
    isc::tools::OutputFile csv(out);
    bool blackBoxesComplete = true;
    std::vector<isc::TelemetryRecord> batch(reader.capacity());
    std::vector<isc::TelemetryRecord> kept;
    kept.reserve(batch.size());
    std::uint64_t seenStops = reader.safetyStops();
    timespec start{};
    clock_gettime(CLOCK_MONOTONIC, &start);
    bool ok = writeHeader(csv);
    while (ok) {
      const bool alive = reader.writerAlive();
      const std::size_t n = reader.drain(batch.data(), batch.size());
      kept.clear();
      for (std::size_t i = 0; i < n; ++i) {
        if (batch[i].tick % static_cast<std::uint64_t>(every) == 0) kept.push_back(batch[i]);
      }
      ok = writeCsv(csv, kept.data(), kept.size()) && csv.flush();
      if (reader.safetyStops() != seenStops) {
        seenStops = reader.safetyStops();
        // The black box: every tick of the ring, not just every N-th.
        blackBoxesComplete = writeBlackBox(reader, blackbox) && blackBoxesComplete;
      }
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const double elapsed =
          static_cast<double>(now.tv_sec - start.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec - start.tv_nsec);
      if ((!alive && n == 0) || g_stop || (duration >= 0.0 && elapsed >= duration)) break;
      if (n == 0) {
        const timespec nap{0, 5'000'000};
        nanosleep(&nap, nullptr);
      }
    }
    ok = csv.close() && ok;
    if (reader.lost() > 0) {
      std::fprintf(stderr, "isc-record: %llu ticks were overwritten before they could be read\n",
                   static_cast<unsigned long long>(reader.lost()));
    }
    if (!ok) {
      std::fprintf(stderr, "isc-record: telemetry not recorded: %s\n", csv.error().c_str());
      return isc::cli::kExitFailure;
    }
    return blackBoxesComplete ? isc::cli::kExitOk : isc::cli::kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-record: %s\n", e.what());
    return isc::cli::kExitFailure;
  }
}
