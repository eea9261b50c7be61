#pragma once
// The firmware's telemetry ring, followed like isc-record does: a read-only mapping
// (SharedMemorySegment::openReadOnly) and TelemetryReader::drain from a thread of its own.
// The firmware never waits for it (the ring is lock-free; a reader that falls behind is
// lapped and counts the loss), and it never waits for the page: the HTTP side copies what
// it needs under a short lock. It survives the firmware stopping and restarting: the
// segment gone or re-created is reported and attached again.
#include <atomic>
#include <mutex>
#include <string>
#include <thread>

#include "firmware/telemetry/telemetry_ring.hpp"
#include "tools/view/run_source.hpp"

namespace isc::view {

struct LiveOptions {
  std::string ring = "/isc-telemetry";
  double historySeconds = 120.0;  ///< kept for the plots (the newest)
  int historyEvery = 10;          ///< every N-th tick into the history (the newest row always)
};

class LiveSource final : public RunSource {
 public:
  LiveSource(const LiveOptions& options, const SystemConfig& system);
  ~LiveSource() override;
  LiveSource(const LiveSource&) = delete;
  LiveSource& operator=(const LiveSource&) = delete;

  std::shared_ptr<const RunTable> rows() const override;
  std::shared_ptr<const RunTable> latest(std::uint64_t& sequence) const override;
  const ViewGeometry& geometry() const override { return geometry_; }
  const RunTable& plan() const override { return noPlan_; }
  Json events() const override;
  Json status() const override;

 private:
  void follow();
  void note(const std::string& kind, const std::string& text);
  std::vector<double> rowOf(const TelemetryRecord& record) const;

  LiveOptions options_;
  ViewGeometry geometry_;
  RunTable noPlan_;
  std::vector<std::string> columns_;
  std::atomic<bool> stop_{false};

  mutable std::mutex mutex_;  // guards everything below
  RunTable history_;
  std::shared_ptr<const RunTable> latest_;
  std::uint64_t sequence_ = 0;
  std::string state_ = "waiting";  ///< waiting | following | stopped | stalled
  std::string detail_;
  std::uint64_t lost_ = 0, attaches_ = 0, received_ = 0;
  double lastT_ = 0.0;
  std::vector<tools::RunEvent> notes_;  ///< attach, stop, restart (category "live")
  mutable std::shared_ptr<const RunTable> copy_;
  mutable double copyAt_ = -1.0;
  std::thread thread_;  // last: started once everything above exists
};

}  // namespace isc::view
