#pragma once
// Simulated vision: the test publishes samples; latest() reports each one once as
// newSample, then noNewSample, like the shared-memory reader.
#include "hal/vision_pose_source.hpp"

namespace isc::sim {

class SimVisionPoseSource final : public hal::VisionPoseSource {
 public:
  hal::VisionReading latest() noexcept override {
    if (!hasSample_) return {};
    const bool fresh = fresh_;
    fresh_ = false;
    // Built whole, not default-built then assigned: GCC 12 at -O1 with the sanitizers takes the
    // default-built rotation for uninitialised where this is inlined (-Wmaybe-uninitialized).
    return hal::VisionReading{fresh ? hal::VisionReadStatus::kNewSample : hal::VisionReadStatus::kNoNewSample, sample_};
  }

  void publish(const hal::VisionSample& sample) noexcept {
    sample_ = sample;
    hasSample_ = true;
    fresh_ = true;
  }

 private:
  hal::VisionSample sample_{};
  bool hasSample_ = false;
  bool fresh_ = false;
};

}  // namespace isc::sim
