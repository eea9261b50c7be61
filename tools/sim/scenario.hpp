#pragma once
// A scenario for isc-sim: the system config it starts from, the cell's initial state,
// the operator's scripted hand and injected faults (issue "simulated cell": the TOML
// format is a contract integrators' scripts rely on; docs/simulation.md).
#include <string>
#include <string_view>
#include <vector>

#include "drivers/sim/scripted_hand.hpp"
#include "drivers/sim/sim_cell.hpp"
#include "firmware/config/system_config.hpp"

namespace isc {

using sim::HandWindow;

/// The first five are the simulator's (isc-sim); the others exist on the wire only and are
/// applied by isc-cell at the device end (docs/bench.md): isc-sim refuses them.
enum class FaultKind {
  kVisionDropout,
  kHapticLinkLoss,
  kHapticDelay,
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
  double delay = 0.0;     ///< s (haptic_delay)
  double loss = 0.0;      ///< fraction of datagrams dropped (datagram_loss)
  double offset = 0.0;    ///< s ahead of the clock (vision_future_timestamp)
  std::string name;       ///< the kind as written
};

struct Scenario {
  std::string file;
  std::string text;       ///< as read (its SHA-256 goes into summary.json)
  double duration = 0.0;  ///< s
  SystemConfig system;
  std::vector<HandWindow> hand;
  std::vector<FaultWindow> faults;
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
