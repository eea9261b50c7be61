// isc-record: the non-real-time side of telemetry. Drains the firmware's shared-memory
// ring into a CSV file, and writes the black box (the ring's last seconds) to its own
// file whenever the firmware flags a safety stop. Exits when the firmware stops.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "firmware/telemetry/shared_memory.hpp"
#include "firmware/telemetry/telemetry_ring.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

const char* const kUsage =
    "usage: isc-record [--name /SHM] [--out FILE.csv] [--every N] [--blackbox DIR] [--duration S]\n"
    "  --name      telemetry segment (default /isc-telemetry)\n"
    "  --out       CSV file (default telemetry.csv); '-' for stdout\n"
    "  --every     keep every N-th tick (default 1)\n"
    "  --blackbox  directory for black-box dumps on safety stops (default: next to --out)\n"
    "  --duration  stop after S seconds even if the firmware still runs\n";

bool writeCsv(std::FILE* f, const isc::TelemetryRecord* records, std::size_t n) {
  char line[isc::kTelemetryCsvLineMax];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t len = isc::formatTelemetryCsv(records[i], line, sizeof line);
    if (len == 0 || std::fwrite(line, 1, len, f) != len) return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  std::string name = "/isc-telemetry", out = "telemetry.csv", blackbox;
  long every = 1;
  double duration = -1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "isc-record: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--name") name = value();
    else if (a == "--out") out = value();
    else if (a == "--blackbox") blackbox = value();
    else if (a == "--every") every = std::strtol(value().c_str(), nullptr, 10);
    else if (a == "--duration") duration = std::strtod(value().c_str(), nullptr);
    else {
      std::fprintf(stderr, "isc-record: unknown argument '%s'\n%s", a.c_str(), kUsage);
      return 2;
    }
  }
  if (every < 1) {
    std::fprintf(stderr, "isc-record: --every must be >= 1\n");
    return 2;
  }
  if (blackbox.empty()) {
    const auto slash = out.find_last_of('/');
    blackbox = slash == std::string::npos ? "." : out.substr(0, slash);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  // The firmware creates the segment, then initialises the ring: wait a little for both.
  isc::SharedMemorySegment segment;
  isc::TelemetryReader reader;
  std::string problem;
  for (int attempt = 0; attempt < 200; ++attempt) {
    try {
      segment = isc::SharedMemorySegment::openReadOnly(name);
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
    return 1;
  }
  std::FILE* csv = out == "-" ? stdout : std::fopen(out.c_str(), "w");
  if (!csv) {
    std::fprintf(stderr, "isc-record: cannot write %s: %s\n", out.c_str(), std::strerror(errno));
    return 1;
  }
  std::fprintf(csv, "%.*s\n", static_cast<int>(isc::telemetryCsvHeader().size()), isc::telemetryCsvHeader().data());

  std::vector<isc::TelemetryRecord> batch(reader.capacity());
  std::vector<isc::TelemetryRecord> kept;
  kept.reserve(batch.size());
  std::uint64_t seenStops = reader.safetyStops();
  timespec start{};
  clock_gettime(CLOCK_MONOTONIC, &start);
  bool ok = true;
  for (;;) {
    const bool alive = reader.writerAlive();
    const std::size_t n = reader.drain(batch.data(), batch.size());
    kept.clear();
    for (std::size_t i = 0; i < n; ++i) {
      if (batch[i].tick % static_cast<std::uint64_t>(every) == 0) kept.push_back(batch[i]);
    }
    ok = ok && writeCsv(csv, kept.data(), kept.size());
    if (reader.safetyStops() != seenStops) {
      seenStops = reader.safetyStops();
      // The black box: every tick of the ring, not just every N-th.
      std::vector<isc::TelemetryRecord> box(reader.capacity());
      const std::size_t m = reader.snapshot(box.data(), box.size());
      const std::string path = blackbox + "/blackbox-" + std::to_string(reader.safetyStopTick()) + ".csv";
      if (std::FILE* f = std::fopen(path.c_str(), "w")) {
        std::fprintf(f, "%.*s\n", static_cast<int>(isc::telemetryCsvHeader().size()),
                     isc::telemetryCsvHeader().data());
        writeCsv(f, box.data(), m);
        std::fclose(f);
        std::fprintf(stderr, "isc-record: safety stop at tick %llu: black box (%zu ticks) in %s\n",
                     static_cast<unsigned long long>(reader.safetyStopTick()), m, path.c_str());
      } else {
        std::fprintf(stderr, "isc-record: cannot write black box %s: %s\n", path.c_str(), std::strerror(errno));
      }
    }
    timespec now{};
    clock_gettime(CLOCK_MONOTONIC, &now);
    const double elapsed = static_cast<double>(now.tv_sec - start.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec - start.tv_nsec);
    if ((!alive && n == 0) || g_stop || (duration >= 0.0 && elapsed >= duration)) break;
    if (n == 0) {
      const timespec nap{0, 5'000'000};
      nanosleep(&nap, nullptr);
    }
  }
  std::fflush(csv);
  if (csv != stdout) std::fclose(csv);
  if (reader.lost() > 0) {
    std::fprintf(stderr, "isc-record: %llu ticks were overwritten before they could be read\n",
                 static_cast<unsigned long long>(reader.lost()));
  }
  return ok ? 0 : 1;
}
