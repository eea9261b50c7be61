#pragma once
// isc-vision-sim --scene: the vision process of the bench without ViSP. It reads the
// camera's view a simulated cell publishes (the scene truth segment, isc_scene_truth.h)
// and publishes each new view through the vision writer library, stamped with the view's
// own time: a tracker that sees exactly, in a process of its own, so that the firmware's
// vision link can be cut by stopping or killing it (tools/run-bench --vision relay).
#include <csignal>
#include <string>

namespace isc::vision_sim {

struct SceneRelayOptions {
  std::string scene;        ///< the scene truth segment to read
  std::string name;         ///< the vision segment to publish to
  std::string group;        ///< its group ("" keeps the process's)
  double duration = 0.0;    ///< s, 0: until stop is set
  double pollPeriod = 1e-3;  ///< s between reads of the scene truth
};

/// Relays until the duration is over or `stop` is set. Returns the exit code (0, or 1 with
/// the reason on stderr: a segment that cannot be opened, a view refused).
int relayScene(const SceneRelayOptions& options, const volatile std::sig_atomic_t& stop);

}  // namespace isc::vision_sim
