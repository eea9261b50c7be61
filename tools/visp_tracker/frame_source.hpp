#pragma once
// Where the tracker's images come from (docs/vision.md, "Sources"): the cell's camera
// (`v4l2:/dev/videoN`), a folder of recorded frames (`images:DIR`) or the simulated camera
// rendering a simulator's scene truth (`sim:/SHM`). Every frame carries its capture time
// on this machine's CLOCK_MONOTONIC, the firmware's clock (docs/vision.md, "The two traps").
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "tools/visp_tracker/gray_image.hpp"
#include "tools/visp_tracker/tag_scene_renderer.hpp"
#include "tools/visp_tracker/tracker_config.hpp"

namespace isc::visp {

struct Frame {
  GrayImage image;
  double captureTime = 0.0;  ///< CLOCK_MONOTONIC (s): what is published
  double sourceTime = 0.0;   ///< the time the source gave (driver timestamp, recorded time, scene time) (s)
  std::optional<SceneTruth> truth;  ///< what the image shows, when the source knows it (sim:)
};

enum class SourceStatus : std::uint8_t {
  kFrame,    ///< `frame` holds a new image
  kNoFrame,  ///< nothing new this period (sim: no new scene truth)
  kEnded,    ///< no more frames (images: the last one was read)
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// Waits for the next frame (at most about a camera period). Throws std::runtime_error
  /// naming the source and the reason when it fails.
  virtual SourceStatus next(Frame& frame) = 0;
  virtual std::string describe() const = 0;
};

/// `v4l2:DEVICE`, `images:DIR` or `sim:/SHM`. Throws std::invalid_argument for an unknown
/// kind (a usage error) and std::runtime_error naming the device, folder or segment that
/// cannot be opened.
std::unique_ptr<FrameSource> openFrameSource(const std::string& spec, const TrackerConfig& config);

// The three kinds (frame_source.cpp dispatches).
std::unique_ptr<FrameSource> openV4l2Source(const std::string& device, const TrackerConfig& config);
std::unique_ptr<FrameSource> openImageFolderSource(const std::string& folder, const TrackerConfig& config);
std::unique_ptr<FrameSource> openSceneTruthSource(const std::string& segment, const TrackerConfig& config);

}  // namespace isc::visp
