// sim:/SHM — the simulated camera: at the camera's rate, the latest scene truth a
// simulator published (drivers/vision_shm/isc_scene_truth.h) rendered as the configured
// camera would see it. A frame is taken only of a new truth, stamped with the truth's
// time: the image shows the scene at that instant, so a stalled simulator shows up as
// old capture times (the firmware refuses them) rather than as fresh images.
#include <time.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>

#include "drivers/vision_shm/scene_truth_reader.hpp"
#include "tools/visp_tracker/frame_source.hpp"
#include "tools/visp_tracker/pose_record.hpp"

namespace isc::visp {
namespace {

Pose toPose(const drivers::vision_shm::PoseValues& v) {
  isc_vision_pose p{};
  for (std::size_t i = 0; i < 3; ++i) p.p[i] = v.p[i];
  for (std::size_t i = 0; i < 4; ++i) p.q[i] = v.q[i];
  return visp::toPose(p);
}

class SceneTruthSource final : public FrameSource {
 public:
  SceneTruthSource(const std::string& segment, const TrackerConfig& config)
      : name_(segment), reader_(readerConfig(segment)), renderer_(config), period_(1.0 / config.rateHz) {
    ::clock_gettime(CLOCK_MONOTONIC, &next_);
  }

  SourceStatus next(Frame& frame) override {
    // The camera's clock: one exposure per period, on CLOCK_MONOTONIC, never caught up.
    const long ns = next_.tv_nsec + static_cast<long>(std::llround(period_ * 1e9));
    next_.tv_sec += ns / 1000000000L;
    next_.tv_nsec = ns % 1000000000L;
    while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr) == EINTR) {
    }
    drivers::SceneTruthReading r = reader_.latest();
    if (r.status == drivers::SceneTruthStatus::kUntrusted || r.status == drivers::SceneTruthStatus::kNoSample) {
      if (reader_.reopen()) r = reader_.latest();  // the simulator re-created its segment
    }
    if (r.status != drivers::SceneTruthStatus::kNewSample) return SourceStatus::kNoFrame;
    SceneTruth truth;
    truth.cTo = toPose(r.truth.cTo);
    truth.cTg = toPose(r.truth.cTg);
    truth.objectPresent = r.truth.objectPresent;
    truth.gripperPresent = r.truth.gripperPresent;
    renderer_.render(truth, r.truth.sequence, frame.image);
    frame.captureTime = r.truth.sceneTime;
    frame.sourceTime = r.truth.sceneTime;
    frame.truth = truth;
    return SourceStatus::kFrame;
  }

  std::string describe() const override { return "sim:" + name_; }

 private:
  static drivers::SceneTruthReaderConfig readerConfig(const std::string& segment) {
    drivers::SceneTruthReaderConfig c;
    c.name = segment;
    return c;
  }

  std::string name_;
  drivers::SceneTruthReader reader_;
  TagSceneRenderer renderer_;
  double period_;
  timespec next_{};
};

}  // namespace

std::unique_ptr<FrameSource> openSceneTruthSource(const std::string& segment, const TrackerConfig& config) {
  return std::make_unique<SceneTruthSource>(segment, config);
}

}  // namespace isc::visp
