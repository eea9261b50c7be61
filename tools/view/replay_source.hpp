#pragma once
// A run's folder, read once at start-up: telemetry.csv (required: isc-sim's, the bench's
// isc-record output, or a black box, blackbox-<tick>.csv, when it is the only CSV there),
// and when present isc-sim's scene.json (the run's geometry and events), scene.csv (the
// planned trajectory at 10 Hz), summary.json (its fault log) and plan_costs.csv.
#include <string>

#include "tools/view/run_source.hpp"

namespace isc::view {

class ReplaySource final : public RunSource {
 public:
  /// Throws std::runtime_error naming the file and the reason when the folder cannot be
  /// read (no telemetry, a malformed file).
  ReplaySource(const std::string& folder, const SystemConfig& system);

  std::shared_ptr<const RunTable> rows() const override { return rows_; }
  std::shared_ptr<const RunTable> latest(std::uint64_t& sequence) const override;
  const ViewGeometry& geometry() const override { return geometry_; }
  const RunTable& plan() const override { return plan_; }
  Json events() const override { return events_; }
  Json status() const override { return status_; }
  const RunTable& planCosts() const noexcept { return planCosts_; }

 private:
  std::shared_ptr<const RunTable> rows_;
  std::shared_ptr<const RunTable> last_;
  ViewGeometry geometry_;
  RunTable plan_, planCosts_;
  Json events_, status_;
};

}  // namespace isc::view
