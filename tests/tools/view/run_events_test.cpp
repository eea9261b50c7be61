// GIVEN a run's telemetry, WHEN its events are found, THEN faults appear when they start,
// the first constraint when ∫H du leaves 0, one cue peak per push at its maximum, the end last.
#include "tools/common/run_events.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace isc::tools {
namespace {

TEST(RunEvents, FaultsConstraintsPeaksAndTheEnd) {
  RunEventDetector d;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 0.01;
    // Two pushes: a cue bump peaking 4 N at 3 s and one peaking 3 N at 7 s; a small wobble at 9 s.
    const double cue = 4.0 * std::exp(-std::pow((t - 3.0) / 0.3, 2)) + 3.0 * std::exp(-std::pow((t - 7.0) / 0.3, 2)) +
                       0.5 * std::exp(-std::pow((t - 9.0) / 0.2, 2));
    const double hTraj = (t > 2.0 && t < 4.0) || (t > 6.0 && t < 8.0) ? 1e-4 : 0.0;
    const int fault = t >= 5.0 && t < 5.2 ? 1 : 0;
    d.add(t, hTraj, {cue * 0.6, 0.0, cue * 0.8}, fault);
  }
  const std::vector<RunEvent> e = d.events();
  std::vector<std::string> kinds;
  for (const RunEvent& x : e) kinds.push_back(x.kind);
  EXPECT_EQ(kinds, (std::vector<std::string>{"constraint", "cue_peak", "vision_stale", "constraint", "cue_peak", "end"}));
  EXPECT_NEAR(e[0].t, 2.01, 1e-9);
  EXPECT_EQ(e[0].value, 1.0);  // the first constraint says so
  EXPECT_EQ(e[3].value, 0.0);
  EXPECT_NEAR(e[1].t, 3.0, 1e-9);
  EXPECT_NEAR(e[1].value, 4.0, 1e-6);
  EXPECT_NEAR(e[4].t, 7.0, 1e-9);
  EXPECT_EQ(e[2].category, "fault");
  EXPECT_NEAR(e[2].t, 5.0, 1e-9);
  EXPECT_NEAR(e.back().t, 10.0, 1e-9);
}

TEST(RunEvents, NoCueNoPeaksAndAtMostTheLargest) {
  RunEventDetector quiet;
  quiet.add(0.0, 0.0, {0, 0, 0}, 0);
  EXPECT_EQ(quiet.events().size(), 1u);  // the end alone
  RunEventDetector many(CuePeakRule{0.3, 1.0, 2});
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 0.01;
    const double cue = std::fmod(t, 2.0) < 0.1 ? 1.0 + t : 0.0;  // a short bump every 2 s, growing
    many.add(t, 0.0, {cue, 0, 0}, 0);
  }
  int peaks = 0;
  for (const RunEvent& x : many.events()) peaks += x.kind == "cue_peak";
  EXPECT_EQ(peaks, 2);
}

}  // namespace
}  // namespace isc::tools
