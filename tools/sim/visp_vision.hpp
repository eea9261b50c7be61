#pragma once
// isc-sim's `[vision] source = "visp"` (docs/vision.md, docs/simulation.md): the ViSP tag
// tracker measures the simulated camera's view, lock-step at each capture of the cell. Each
// capture is rendered (tag images texture-mapped at the true poses, with the configured
// intrinsics, blur and noise; the frame number seeds the noise) and tracked as a real image
// would be, so the same run gives the same bytes. Built only with ViSP (ISC_HAVE_VISP).
#include <cstdint>
#include <memory>
#include <string>

#include "drivers/sim/sim_cell.hpp"

namespace isc {

class VispVisionTracker final : public sim::SimVisionTracker {
 public:
  /// Loads config/vision/tracker.toml (or the scenario's tracker_config); throws ConfigError
  /// naming the file and key.
  explicit VispVisionTracker(const std::string& configPath);
  ~VispVisionTracker() override;
  VispVisionTracker(const VispVisionTracker&) = delete;
  VispVisionTracker& operator=(const VispVisionTracker&) = delete;

  hal::VisionSample measure(const hal::VisionSample& truth) override;

  std::uint64_t frames() const noexcept { return frames_; }
  std::uint64_t objectLost() const noexcept { return objectLost_; }
  std::uint64_t gripperLost() const noexcept { return gripperLost_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::uint64_t frames_ = 0;
  std::uint64_t objectLost_ = 0;
  std::uint64_t gripperLost_ = 0;
};

}  // namespace isc
