// isc-visp-tracker --config FILE --source SOURCE [--name /SHM] [--group G] [--duration S]
//                  [--out DIR] [--overlay-every N]
// The vision process of the cell (docs/vision.md): AprilTag tracking of the object and the
// gripper with ViSP, published to the firmware through the vision writer library, one
// sample per image, stamped with the image's capture time on CLOCK_MONOTONIC.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "drivers/vision_shm/isc_vision_writer.h"
#include "firmware/config/config_error.hpp"
#include "tools/common/command_line.hpp"
#include "tools/common/output_file.hpp"
#include "tools/visp_tracker/detection_overlay.hpp"
#include "tools/visp_tracker/frame_log.hpp"
#include "tools/visp_tracker/frame_source.hpp"
#include "tools/visp_tracker/pose_record.hpp"
#include "tools/visp_tracker/tag_tracker.hpp"
#include "tools/visp_tracker/tracker_config.hpp"

namespace {

std::atomic<bool> stopRequested{false};
void onSignal(int) { stopRequested.store(true); }

int fail(const std::string& why) {
  std::fprintf(stderr, "isc-visp-tracker: %s\n", why.c_str());
  return isc::cli::kExitFailure;
}

struct Options {
  std::string config;
  std::string source;
  std::string name = "/isc_vision";
  std::string group;
  double duration = 0.0;  ///< 0: until stopped (or the images end)
  std::string out;
  long overlayEvery = -1;  ///< -1: the config's
};

struct Counts {
  long frames = 0;
  long published = 0;
  long objectSeen = 0;
  long gripperSeen = 0;
};

/// The whole run once the command line is parsed; exit code.
int run(const Options& o) {
  isc::visp::TrackerConfig config;
  try {
    config = isc::visp::loadTrackerConfig(o.config);
  } catch (const isc::ConfigError& e) {
    std::fprintf(stderr, "isc-visp-tracker: %s\n", e.what());
    return isc::cli::kExitUsage;
  }
  const long overlayEvery = o.overlayEvery >= 0 ? o.overlayEvery : config.overlayEvery;

  std::unique_ptr<isc::visp::FrameSource> source;
  try {
    source = isc::visp::openFrameSource(o.source, config);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "isc-visp-tracker: --source: %s\n", e.what());
    return isc::cli::kExitUsage;
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  std::optional<isc::visp::FrameLog> log;
  if (!o.out.empty()) {
    try {
      isc::tools::makeDirectories(o.out);
      log.emplace(o.out + "/frames.csv");
    } catch (const std::exception& e) {
      return fail(e.what());
    }
  }
  isc::visp::TagTracker tracker(config);
  // The detector's first image costs its allocations (a few hundred ms): spent here, on a
  // blank image, not on the first real frame, which would arrive too old to be used.
  (void)tracker.track(isc::visp::GrayImage(config.camera.width, config.camera.height, 0), 0.0);
  char err[256] = {};
  isc_vision_writer* writer = isc_vision_writer_open_group(o.name.c_str(), 0640, o.group.c_str(), err, sizeof err);
  if (writer == nullptr) return fail(err);

  std::printf("%s: %s -> %s (%dx%d, %zu object and %zu gripper tags)\n", isc::cli::versionLine("isc-visp-tracker").c_str(),
              source->describe().c_str(), o.name.c_str(), config.camera.width, config.camera.height,
              config.object.tags.size(), config.gripper.tags.size());
  std::fflush(stdout);
  const double start = isc_vision_clock_now();
  Counts n;
  int code = isc::cli::kExitOk;
  isc::visp::Frame frame;
  while (!stopRequested.load() && (o.duration <= 0.0 || isc_vision_clock_now() - start < o.duration)) {
    isc::visp::SourceStatus status;
    try {
      status = source->next(frame);
    } catch (const std::exception& e) {
      code = fail(e.what());
      break;
    }
    if (status == isc::visp::SourceStatus::kEnded) break;
    if (status == isc::visp::SourceStatus::kNoFrame) continue;
    const isc::visp::TrackResult r = tracker.track(frame.image, frame.captureTime);
    const double detectionTime = isc_vision_clock_now();
    const isc_vision_pose cMo = isc::visp::toRecord(r.object.pose);
    const isc_vision_pose cMg = isc::visp::toRecord(r.gripper.pose);
    if (isc_vision_writer_publish(writer, &cMo, static_cast<int>(r.object.quality), &cMg,
                                  static_cast<int>(r.gripper.quality), r.captureTime) != 0) {
      code = fail("publish refused by the vision writer (a non-finite pose at t = " + std::to_string(r.captureTime) + ")");
      break;
    }
    ++n.published;
    n.objectSeen += r.object.quality != isc::hal::PoseQuality::kLost ? 1 : 0;
    n.gripperSeen += r.gripper.quality != isc::hal::PoseQuality::kLost ? 1 : 0;
    if (log && !log->write(n.frames, frame.sourceTime, detectionTime, r, frame.truth)) {
      code = fail(log->error());
      break;
    }
    if (!o.out.empty() && overlayEvery > 0 && n.frames % overlayEvery == 0) {
      char file[64];
      std::snprintf(file, sizeof file, "/overlay_%06ld.png", n.frames);
      try {
        isc::visp::writeOverlay(o.out + file, frame.image, r, config);
      } catch (const std::exception& e) {
        code = fail(e.what());
        break;
      }
    }
    ++n.frames;
  }
  if (log && !log->close() && code == isc::cli::kExitOk) code = fail(log->error());
  std::printf("isc-visp-tracker: %ld frames, %ld samples published to %s (sequence %llu); object seen in %ld, gripper in %ld\n",
              n.frames, n.published, o.name.c_str(), static_cast<unsigned long long>(isc_vision_writer_sequence(writer)),
              n.objectSeen, n.gripperSeen);
  isc_vision_writer_close(writer, 0);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The cell's vision process: AprilTag (tag36h11) tracking of the object and the gripper with ViSP, each image's\n"
      "poses (camera frame) published to the firmware through the vision writer library, stamped with the image's\n"
      "capture time on CLOCK_MONOTONIC (docs/vision.md)."};
  isc::cli::configure(app, "isc-visp-tracker",
                      "Sources: v4l2:/dev/videoN (the camera, vpV4l2Grabber), images:DIR (DIR/times.csv lists\n"
                      "'file,capture_time_s', replayed at the recorded pace), sim:/SHM (renders the scene truth a\n"
                      "simulator publishes, drivers/vision_shm/isc_scene_truth.h, at the config's rate).\n"
                      "Exit codes: 0 ran for the duration, until SIGINT/SIGTERM or to the last image; 1 a failure,\n"
                      "named on stderr (camera, folder or segment absent, an output not written, a publish refused);\n"
                      "2 bad arguments, a bad --source or a bad configuration key (named).");
  Options o;
  app.add_option("--config", o.config, "Tracker configuration (TOML, e.g. config/vision/tracker.toml)")->required();
  app.add_option("--source", o.source, "v4l2:/dev/videoN, images:DIR or sim:/SHM")->required();
  app.add_option("--name", o.name, "Vision segment to publish to (default /isc_vision)");
  app.add_option("--group", o.group, "Give the vision segment this group (the firmware's; default: the tracker's own)");
  app.add_option("--duration", o.duration, "Seconds to run (default: until stopped, or the last image)")
      ->check(isc::cli::positive());
  app.add_option("--out", o.out, "Write DIR/frames.csv (every frame) and DIR/overlay_N.png (every N frames)");
  app.add_option("--overlay-every", o.overlayEvery, "Frames between two overlays (default: the config's; 0: none)")
      ->check(isc::cli::atLeast(0));
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;

  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  try {
    return run(o);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}
