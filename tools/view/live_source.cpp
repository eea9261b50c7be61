#include "tools/view/live_source.hpp"

#include <sys/stat.h>
#include <time.h>

#include <cstdlib>
#include <cstring>

#include "drivers/common/shared_memory.hpp"

namespace isc::view {

namespace {

double monotonic() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

void nap(long nanoseconds) {
  const timespec t{0, nanoseconds};
  nanosleep(&t, nullptr);
}

/// The segment's identity: a firmware that restarts creates a new one under the same name.
ino_t inodeOf(const std::string& name) {
  if (name.empty()) return 0;
  struct stat st {};
  return ::stat(("/dev/shm/" + name.substr(name.front() == '/' ? 1 : 0)).c_str(), &st) == 0 ? st.st_ino : 0;
}

std::vector<std::string> csvColumns() {
  std::vector<std::string> columns;
  const std::string_view header = telemetryCsvHeader();
  std::size_t start = 0;
  while (start <= header.size()) {
    const std::size_t comma = header.find(',', start);
    columns.emplace_back(header.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return columns;
}

}  // namespace

LiveSource::LiveSource(const LiveOptions& options, const SystemConfig& system)
    : options_(options), geometry_(viewGeometry(system)), columns_(csvColumns()), history_(columns_) {
  thread_ = std::thread([this] { follow(); });
}

LiveSource::~LiveSource() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

std::vector<double> LiveSource::rowOf(const TelemetryRecord& record) const {
  // Through the CSV formatter: the live rows are exactly what isc-record writes (%.17g
  // round-trips), in the contract's columns, with no second list of them to keep in step.
  char line[kTelemetryCsvLineMax];
  const std::size_t n = formatTelemetryCsv(record, line, sizeof line);
  std::vector<double> row(columns_.size(), 0.0);
  const char* p = line;
  for (std::size_t i = 0; i < row.size() && n > 0; ++i) {
    char* end = nullptr;
    row[i] = std::strtod(p, &end);
    p = *end == ',' ? end + 1 : end;
  }
  return row;
}

void LiveSource::note(const std::string& kind, const std::string& text) {
  std::lock_guard lock(mutex_);
  notes_.push_back({lastT_, kind, "live", 0.0});
  detail_ = text;
}

void LiveSource::follow() {
  const auto keep = static_cast<std::size_t>(options_.historySeconds * 1000.0 / options_.historyEvery) + 1;
  while (!stop_) {
    // Attach (the firmware may not be running yet, or may be restarting).
    drivers::SharedMemorySegment segment;
    TelemetryReader reader;
    std::string problem;
    try {
      segment = drivers::SharedMemorySegment::openReadOnly(options_.ring);
      const char* why = nullptr;
      if (!reader.attach(segment.data(), segment.size(), &why)) problem = options_.ring + ": " + why;
    } catch (const std::exception& e) {
      problem = e.what();
    }
    if (!problem.empty()) {
      {
        std::lock_guard lock(mutex_);
        if (state_ == "following" || state_ == "stalled") notes_.push_back({lastT_, "firmware_gone", "live", 0.0});
        state_ = "waiting";
        detail_ = problem;
      }
      nap(200'000'000);
      continue;
    }
    const ino_t inode = inodeOf(options_.ring);
    {
      std::lock_guard lock(mutex_);
      ++attaches_;
      // A new segment is a new run: its time starts again, the old history would mislead.
      history_.clear();
      notes_.clear();
      sequence_ += 1;
      notes_.push_back({0.0, attaches_ == 1 ? "attached" : "reattached", "live", 0.0});
      state_ = "following";
      detail_ = options_.ring;
    }
    std::vector<TelemetryRecord> batch(reader.capacity());
    double lastData = monotonic();
    while (!stop_) {
      const std::size_t n = reader.drain(batch.data(), batch.size());
      if (segment.truncated() || reader.broken()) {
        note("ring_broken", options_.ring + " was truncated or re-created under the viewer");
        break;
      }
      if (n > 0) {
        lastData = monotonic();
        std::vector<std::vector<double>> kept;
        for (std::size_t i = 0; i < n; ++i) {
          if (batch[i].tick % static_cast<std::uint64_t>(options_.historyEvery) == 0) kept.push_back(rowOf(batch[i]));
        }
        auto newest = std::make_shared<RunTable>(columns_);
        newest->append(rowOf(batch[n - 1]));
        std::lock_guard lock(mutex_);
        for (const auto& row : kept) history_.append(row);
        history_.keepLast(keep);
        latest_ = std::move(newest);
        ++sequence_;
        received_ += n;
        lost_ = reader.lost();
        lastT_ = batch[n - 1].t;
        if (state_ != "following") {
          state_ = "following";
          detail_ = options_.ring;
        }
        continue;  // more may be waiting
      }
      const double quiet = monotonic() - lastData;
      if (!reader.writerAlive()) {
        std::lock_guard lock(mutex_);
        if (state_ != "stopped") notes_.push_back({lastT_, "firmware_stopped", "live", 0.0});
        state_ = "stopped";
        detail_ = "the firmware stopped; waiting for it to start again";
      } else if (quiet > 1.0) {
        std::lock_guard lock(mutex_);
        if (state_ != "stalled") notes_.push_back({lastT_, "firmware_stalled", "live", 0.0});
        state_ = "stalled";
        detail_ = "no new record for more than 1 s";
      }
      // A restarted firmware replaces the segment under the same name: look for it while quiet.
      if (quiet > 0.3 && inodeOf(options_.ring) != inode) break;
      nap(5'000'000);  // like isc-record: a 5 ms nap when the ring is empty, ~200 polls/s
    }
  }
}

std::shared_ptr<const RunTable> LiveSource::rows() const {
  // A copy for the page at most every 200 ms: the lock is held for one memcpy, and the
  // follower, who never waits long, has the ring's seconds of slack anyway.
  std::lock_guard lock(mutex_);
  const double now = monotonic();
  if (!copy_ || now - copyAt_ > 0.2) {
    copy_ = std::make_shared<const RunTable>(history_);
    copyAt_ = now;
  }
  return copy_;
}

std::shared_ptr<const RunTable> LiveSource::latest(std::uint64_t& sequence) const {
  std::lock_guard lock(mutex_);
  sequence = latest_ ? sequence_ : 0;
  return latest_;
}

Json LiveSource::events() const {
  const auto history = rows();
  std::vector<tools::RunEvent> all = detectEvents(*history);
  // A live run has no end yet: the detector's last row is just the newest one.
  std::erase_if(all, [](const tools::RunEvent& e) { return e.kind == "end"; });
  {
    std::lock_guard lock(mutex_);
    all.insert(all.end(), notes_.begin(), notes_.end());
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.t < b.t; });
  return eventsJson(all);
}

Json LiveSource::status() const {
  std::lock_guard lock(mutex_);
  Json s;
  s["mode"] = "live";
  s["ring"] = options_.ring;
  s["state"] = state_;
  s["detail"] = detail_;
  s["attaches"] = attaches_;
  s["records_received"] = received_;
  s["records_lost"] = lost_;
  s["t_last"] = lastT_;
  s["history_rows"] = history_.rows();
  s["columns"] = columns_;
  return s;
}

}  // namespace isc::view
