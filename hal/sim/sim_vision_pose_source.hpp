#pragma once
// Simulated vision: the test publishes samples; latest() reports each one once as
// newSample, then noNewSample, like the shared-memory reader.
#include "hal/vision_pose_source.hpp"

namespace isc::hal {

class SimVisionPoseSource final : public VisionPoseSource {
 public:
  VisionReading latest() noexcept override {
    if (!hasSample_) return {};
    VisionReading r;
    r.sample = sample_;
    r.status = fresh_ ? VisionReadStatus::newSample : VisionReadStatus::noNewSample;
    fresh_ = false;
    return r;
  }

  void publish(const VisionSample& sample) noexcept {
    sample_ = sample;
    hasSample_ = true;
    fresh_ = true;
  }

 private:
  VisionSample sample_{};
  bool hasSample_ = false;
  bool fresh_ = false;
};

}  // namespace isc::hal
