#include "tools/common/run_events.hpp"

#include <algorithm>
#include <cmath>

#include "firmware/telemetry/telemetry_record.hpp"

namespace isc::tools {

void RunEventDetector::add(double t, double hTraj, const std::array<double, 3>& f, int fault) {
  if (fault != lastFault_ && fault != 0) {
    changes_.push_back({t, faultName(static_cast<FaultCode>(fault)), "fault", static_cast<double>(fault)});
  }
  lastFault_ = fault;
  // The cue is exactly zero while ∫H du is (docs/experiments.md): its rise is the constraint met.
  if (hTraj > 0.0 && !(lastHTraj_ > 0.0)) {
    changes_.push_back({t, "constraint", "event", constraintSeen_ ? 0.0 : 1.0});
    constraintSeen_ = true;
  }
  lastHTraj_ = hTraj;
  t_.push_back(t);
  cue_.push_back(std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]));
}

std::vector<RunEvent> RunEventDetector::events() const {
  std::vector<RunEvent> out = changes_;
  const double largest = cue_.empty() ? 0.0 : *std::max_element(cue_.begin(), cue_.end());
  if (largest > 0.0 && std::isfinite(largest)) {
    // Episodes above the threshold, merged across short dips; each one's maximum is a peak.
    const double threshold = rule_.episodeFraction * largest;
    std::vector<RunEvent> peaks;
    double lastAbove = -1e300;
    for (std::size_t i = 0; i < cue_.size(); ++i) {
      if (!(cue_[i] >= threshold)) continue;
      if (peaks.empty() || t_[i] - lastAbove > rule_.mergeGap) peaks.push_back({t_[i], "cue_peak", "event", cue_[i]});
      if (cue_[i] > peaks.back().value) {
        peaks.back().t = t_[i];
        peaks.back().value = cue_[i];
      }
      lastAbove = t_[i];
    }
    std::stable_sort(peaks.begin(), peaks.end(),
                     [](const RunEvent& a, const RunEvent& b) { return a.value > b.value; });
    if (peaks.size() > static_cast<std::size_t>(rule_.maxPeaks)) peaks.resize(static_cast<std::size_t>(rule_.maxPeaks));
    out.insert(out.end(), peaks.begin(), peaks.end());
  }
  if (!t_.empty()) out.push_back({t_.back(), "end", "event", 0.0});
  std::stable_sort(out.begin(), out.end(), [](const RunEvent& a, const RunEvent& b) { return a.t < b.t; });
  return out;
}

}  // namespace isc::tools
