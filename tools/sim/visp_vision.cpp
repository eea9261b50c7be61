#include "tools/sim/visp_vision.hpp"

#include "tools/visp_tracker/tag_scene_renderer.hpp"
#include "tools/visp_tracker/tag_tracker.hpp"
#include "tools/visp_tracker/tracker_config.hpp"

namespace isc {

struct VispVisionTracker::Impl {
  explicit Impl(const visp::TrackerConfig& c) : camera(c), tracker(c) {}
  visp::TagSceneRenderer camera;
  visp::TagTracker tracker;
  visp::GrayImage image;
};

VispVisionTracker::VispVisionTracker(const std::string& configPath)
    : impl_(std::make_unique<Impl>(visp::loadTrackerConfig(configPath))) {}

VispVisionTracker::~VispVisionTracker() = default;

hal::VisionSample VispVisionTracker::measure(const hal::VisionSample& truth) {
  visp::SceneTruth scene;
  scene.cTo = truth.cTo;
  scene.cTg = truth.cTg;
  impl_->camera.render(scene, frames_++, impl_->image);
  const visp::TrackResult r = impl_->tracker.track(impl_->image, truth.captureTime);
  hal::VisionSample measured = truth;
  measured.cTo = r.object.pose;
  measured.cToQuality = r.object.quality;
  measured.cTg = r.gripper.pose;
  measured.cTgQuality = r.gripper.quality;
  if (r.object.quality == hal::PoseQuality::kLost) ++objectLost_;
  if (r.gripper.quality == hal::PoseQuality::kLost) ++gripperLost_;
  return measured;
}

}  // namespace isc
