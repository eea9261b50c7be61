// isc-record: the non-real-time side of telemetry. Drains the firmware's shared-memory
// ring into a CSV file, and writes the black box (the ring's last seconds) to its own
// file whenever the firmware flags a safety stop. Exits when the firmware stops.
// Every write is checked: a failure names the file and the reason and makes the exit
// code non-zero (docs/telemetry.md).
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>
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
    "An existing --out with the same columns is appended to; one with other columns (another version) is\n"
    "moved aside to FILE.<UTC time> first, as --rotate always does. Nothing recorded is truncated.\n"
    "The ring is read only from a segment owned by --owner (the firmware's user; default this user),\n"
    "not world-writable: a ring pre-created by anyone else is refused.\n"
    "Exit codes: 0 the firmware stopped (or --duration elapsed) and everything was written; 1 the ring\n"
    "could not be attached (missing, another owner) or went away under the recorder, the black-box directory is not a writable\n"
    "directory, or a write failed (telemetry CSV or black box: the file and the reason on stderr;\n"
    "draining stops at a telemetry write error); 2 bad arguments.";

/// How --out is opened: appended to when it already holds this build's columns, else the
/// old file is moved aside (FILE.<UTC time>) so a restart never truncates a record.
std::string prepareOut(const std::string& out, bool rotate, bool& writeHeader) {
  writeHeader = true;
  // Only a regular file is a recording to continue: a device or a pipe is written as it is.
  struct stat st {};
  if (out == "-" || ::stat(out.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return "w";
  std::FILE* existing = std::fopen(out.c_str(), "r");
  if (existing == nullptr) return "w";
  char line[isc::kTelemetryCsvLineMax] = {};
  const bool hasLine = std::fgets(line, sizeof line, existing) != nullptr;
  std::fclose(existing);
  std::string first = hasLine ? line : "";
  while (!first.empty() && (first.back() == '\n' || first.back() == '\r')) first.pop_back();
  if (!rotate && (!hasLine || first == isc::telemetryCsvHeader())) {
    writeHeader = !hasLine;
    return "a";
  }
  std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  const std::string aside = out + "." + stamp;
  if (std::rename(out.c_str(), aside.c_str()) != 0) {
    throw std::runtime_error(out + ": cannot move the previous recording aside to " + aside + ": " + std::strerror(errno));
  }
  std::fprintf(stderr, "isc-record: the previous %s (%s) is now %s\n", out.c_str(),
               first == isc::telemetryCsvHeader() ? "--rotate" : "other columns", aside.c_str());
  return "w";
}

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
  std::string ownerName;
  app.add_option("--owner", ownerName,
                 "The user (name or uid) that must own the ring: the firmware's (default: this user)");
  bool rotate = false;
  app.add_flag("--rotate", rotate, "Move an existing --out aside (FILE.<UTC time>) instead of appending to it");
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;
  // Whose ring this is: checked with fstat on the descriptor that is mapped (openReadOnly),
  // as the firmware checks the vision segment's writer.
  isc::drivers::SegmentOwner owner;
  owner.uid = getuid();
  if (!ownerName.empty()) {
    char* end = nullptr;
    const unsigned long id = std::strtoul(ownerName.c_str(), &end, 10);
    if (end != ownerName.c_str() && *end == '\0') {
      owner.uid = static_cast<uid_t>(id);
    } else if (const passwd* pw = getpwnam(ownerName.c_str()); pw != nullptr) {
      owner.uid = pw->pw_uid;
    } else {
      std::fprintf(stderr, "isc-record: --owner %s: no such user\n", ownerName.c_str());
      return isc::cli::kExitUsage;
    }
  }
  if (blackbox.empty()) {
    const auto slash = out.find_last_of('/');
    blackbox = slash == std::string::npos ? "." : out.substr(0, slash);
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  // The black boxes matter most on the day something goes wrong: check where they go now.
  struct stat box {};
  const char* unusable = ::stat(blackbox.c_str(), &box) != 0           ? std::strerror(errno)
                         : !S_ISDIR(box.st_mode)                        ? "not a directory"
                         : ::access(blackbox.c_str(), W_OK | X_OK) != 0 ? "not writable by this user"
                                                                        : nullptr;
  if (unusable != nullptr) {
    std::fprintf(stderr, "isc-record: black-box directory %s: %s\n", blackbox.c_str(), unusable);
    return isc::cli::kExitFailure;
  }

  // The firmware creates the segment, then initialises the ring: wait a little for both.
  isc::drivers::SharedMemorySegment segment;
  isc::TelemetryReader reader;
  std::string problem;
  for (int attempt = 0; attempt < 200; ++attempt) {
    try {
      segment = isc::drivers::SharedMemorySegment::openReadOnly(name, owner);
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
    bool header = true;
    const std::string mode = prepareOut(out, rotate, header);
    isc::tools::OutputFile csv(out, mode.c_str());
    bool blackBoxesComplete = true;
    std::vector<isc::TelemetryRecord> batch(reader.capacity());
    std::vector<isc::TelemetryRecord> kept;
    kept.reserve(batch.size());
    std::uint64_t seenStops = reader.safetyStops();
    timespec start{};
    clock_gettime(CLOCK_MONOTONIC, &start);
    bool ok = !header || writeHeader(csv);
    bool ringGone = false;
    while (ok) {
      const bool alive = reader.writerAlive();
      const std::size_t n = reader.drain(batch.data(), batch.size());
      if (segment.truncated() || reader.broken()) {
        ringGone = true;  // truncated or re-created under us: what it holds now is not the firmware's record
        break;
      }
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
    if (ringGone) {
      std::fprintf(stderr, "isc-record: the telemetry ring %s was truncated or re-created under the recorder; "
                           "what was drained before is in %s\n", name.c_str(), out.c_str());
      return isc::cli::kExitFailure;
    }
    return blackBoxesComplete ? isc::cli::kExitOk : isc::cli::kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-record: %s\n", e.what());
    return isc::cli::kExitFailure;
  }
}
