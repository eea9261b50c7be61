#pragma once
// Simulated vision: the test publishes samples; latest() reports each one once as
// newSample, then noNewSample, like the shared-memory reader.
#include "hal/vision_pose_source.hpp"

namespace isc::sim {

class SimVisionPoseSource final : public hal::VisionPoseSource {
 public:
  hal::VisionReading latest() noexcept override {
    if (!hasSample_) return {};
    hal::VisionReading r;
    r.sample = sample_;
    r.status = fresh_ ? hal::VisionReadStatus::newSample : hal::VisionReadStatus::noNewSample;
    fresh_ = false;
    return r;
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
