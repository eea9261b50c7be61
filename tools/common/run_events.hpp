#pragma once
// The moments that explain a run, found in its telemetry: faults as they appear, the plan
// entering a constraint band (∫H du leaving 0, the cue switching on), the peaks of the
// force cue f (eq. 16) and the end. isc-sim writes them into scene.json for the plotter's
// scene figure; isc-view finds them in any telemetry (a bench run, a black box) for its
// event markers and "next event". Tools only: it keeps every sample, it is not the loop's.
#include <array>
#include <string>
#include <vector>

namespace isc::tools {

struct RunEvent {
  double t = 0.0;        ///< s
  std::string kind;      ///< a fault's name (docs/telemetry.md), "constraint", "cue_peak" or "end"
  std::string category;  ///< "fault" or "event"
  double value = 0.0;    ///< cue_peak: |f| (N); constraint: 1 for the first entry; fault: its code
};

/// How cue peaks are told apart from the cue's wobble.
struct CuePeakRule {
  double episodeFraction = 0.3;  ///< an episode is where |f| >= this fraction of the run's largest |f|
  double mergeGap = 1.0;         ///< s: episodes closer than this are one push
  int maxPeaks = 4;              ///< the largest, in time order
};

/// Fed one telemetry row at a time (any rate, time increasing), then asked for the events.
class RunEventDetector {
 public:
  explicit RunEventDetector(CuePeakRule rule = {}) : rule_(rule) {}

  /// t (s), H_traj = ∫_u^1 H du, the cue f (N) and the fault column of one row.
  void add(double t, double hTraj, const std::array<double, 3>& f, int fault);
  /// Every event in time order (faults, constraint entries, cue peaks, the end).
  std::vector<RunEvent> events() const;

 private:
  CuePeakRule rule_;
  std::vector<double> t_, cue_;
  std::vector<RunEvent> changes_;  ///< faults and constraint entries, found on the way
  double lastHTraj_ = 0.0;
  int lastFault_ = 0;
  bool constraintSeen_ = false;
};

}  // namespace isc::tools
