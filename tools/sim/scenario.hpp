#pragma once
// A scenario for isc-sim: the system config it starts from, the cell's initial state,
// the operator's scripted hand and injected faults (issue "simulated cell": the TOML
// format is a contract integrators' scripts rely on; docs/simulation.md).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "drivers/sim/scripted_hand.hpp"
#include "drivers/sim/sim_cell.hpp"
#include "firmware/config/system_config.hpp"

namespace isc {

using sim::HandWindow;

/// The first six are the simulator's (isc-sim); the others exist on the wire only and are
/// applied by isc-cell at the device end (docs/bench.md): isc-sim refuses them.
enum class FaultKind {
  kVisionDropout,
  kHapticLinkLoss,
  kHapticDelay,
  kHapticLoss,
  kDriveFault,
  kLoopStall,
  kHeartbeatLoss,
  kDatagramLoss,
  kEstop,
  kVisionFutureTimestamp
};

/// True for the kinds only the bench applies.
bool benchOnly(FaultKind kind) noexcept;

struct FaultWindow {
  double at = 0.0;        ///< s
  double duration = 0.0;  ///< s
  FaultKind kind = FaultKind::kVisionDropout;
  double delayUp = 0.0;   ///< s, device → PC (haptic_delay: delay_up_ms, else delay_ms)
  double delayDown = 0.0; ///< s, PC → device (haptic_delay: delay_down_ms, else delay_ms)
  double jitter = 0.0;    ///< s (haptic_delay, haptic_loss: jitter_ms)
  double loss = 0.0;      ///< fraction of datagrams dropped each way (haptic_loss, datagram_loss)
  std::uint64_t seed = 1; ///< the loss and jitter draws (haptic_delay, haptic_loss: seed)
  double offset = 0.0;    ///< s ahead of the clock (vision_future_timestamp)
  std::string name;       ///< the kind as written
};

/// Largest one-way delay and jitter a scenario may ask for (ms): with the cell's 512-period
/// link ring at 1 kHz, every datagram in flight is still held.
inline constexpr double kMaxScenarioDelayMs = 250.0;
inline constexpr double kMaxScenarioJitterMs = 50.0;

/// Who measures the camera's view in isc-sim ([vision] source).
enum class VisionSource : std::uint8_t {
  kIdeal,  ///< the simulated cell's ideal tracker (true poses with seeded noise, [sim] vision_*_noise)
  kVisp,   ///< the ViSP tracker on rendered images, lock-step (tools/visp_tracker, docs/vision.md)
};

struct Scenario {
  std::string file;
  std::string text;       ///< as read (its SHA-256 goes into summary.json)
  double duration = 0.0;  ///< s
  SystemConfig system;
  std::vector<HandWindow> hand;
  std::vector<FaultWindow> faults;
  VisionSource vision = VisionSource::kIdeal;
  std::string trackerConfig;  ///< [vision] tracker_config, resolved (kVisp)
};

/// Parses a scenario; `directory` resolves its `system` path. Throws ConfigError naming
/// the key (and the file).
Scenario parseScenario(std::string_view text, const std::string& file, const std::string& directory);
Scenario loadScenario(const std::string& path);

/// The faults active at time t.
sim::SimFaults faultsAt(const std::vector<FaultWindow>& faults, double t) noexcept;

/// The loop stall that starts at time t (s of world time with no tick), 0 if none: the
/// firmware's process stopped while the cell goes on (docs/simulation.md).
double stallStartingAt(const std::vector<FaultWindow>& faults, double t, double period) noexcept;

}  // namespace isc
