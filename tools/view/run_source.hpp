#pragma once
// Where isc-view's rows come from: a run's folder (replay) or the firmware's telemetry ring
// (live). The HTTP side only asks; a source never waits for it.
#include <cstdint>
#include <memory>
#include <vector>

#include "tools/common/run_events.hpp"
#include "tools/view/run_table.hpp"
#include "tools/view/view_geometry.hpp"

namespace isc::view {

class RunSource {
 public:
  virtual ~RunSource() = default;
  /// The rows so far (replay: all of them) as a consistent copy.
  virtual std::shared_ptr<const RunTable> rows() const = 0;
  /// The newest row alone and its sequence number (changes with every new row; 0: none yet).
  virtual std::shared_ptr<const RunTable> latest(std::uint64_t& sequence) const = 0;
  virtual const ViewGeometry& geometry() const = 0;
  /// The 10 Hz planned trajectory (isc-sim's scene.csv); empty when the source has none.
  virtual const RunTable& plan() const = 0;
  /// Faults and events, time order: [{t, kind, category, value}].
  virtual Json events() const = 0;
  /// {"mode": "replay" | "live", ...}: what the page says about its source.
  virtual Json status() const = 0;
};

/// Events as JSON objects.
Json eventsJson(const std::vector<tools::RunEvent>& events);
/// The events found in rows (t, H_traj, f_1..f_3, fault; a missing column reads 0).
std::vector<tools::RunEvent> detectEvents(const RunTable& rows);

}  // namespace isc::view
