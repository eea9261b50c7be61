#pragma once
// The ViSP tag tracker (docs/vision.md, "What the tracker does"): finds the tag36h11 tags
// in a grey image (vpDetectorAprilTag), estimates each tag's pose from its four corners
// and the camera's intrinsics (homography, then ViSP's virtual visual servoing), rejects
// a tag whose corners it reprojects worse than the bound, and gives the pose of each body
// (object o, gripper g) in the camera frame: with several of a body's tags in view, one
// pose fitted to all their corners at once (vpPose, started from the best single tag).
// A tag's two planar pose solutions are told apart by the body's previous pose when both
// fit. Deterministic (one detector thread): the same images in the same order give the
// same poses. No clock is read: the caller stamps and times.
#include <array>
#include <memory>
#include <vector>

#include "control/math/types.hpp"
#include "hal/vision_pose_source.hpp"
#include "tools/visp_tracker/gray_image.hpp"
#include "tools/visp_tracker/tracker_config.hpp"

namespace isc::visp {

enum class TagOwner : std::uint8_t { kObject, kGripper, kUnknown };

/// One tag found in the image.
struct TagObservation {
  int id = -1;
  TagOwner owner = TagOwner::kUnknown;
  std::array<std::array<double, 2>, 4> corners{};  ///< (u, v) px, in ViSP's corner order
  Pose cTt{};                                     ///< the tag's pose (meaningless for unknown ids)
  double reprojectionErrorPx = 0.0;               ///< RMS over the four corners (px)
  bool accepted = false;                          ///< a configured tag fitting within the bound
  bool ambiguous = false;  ///< both planar pose solutions fit and nothing told them apart (no track yet)
};

/// One body's pose as measured in this image.
struct BodyEstimate {
  Pose pose{};                                        ///< cTo or cTg (m); the last good one when lost
  hal::PoseQuality quality = hal::PoseQuality::kLost;  ///< ok / degraded / lost (rule: docs/vision.md)
  double reprojectionErrorPx = 0.0;                   ///< RMS over every corner used (px); 0 when lost
  int tagsUsed = 0;
};

struct TrackResult {
  double captureTime = 0.0;  ///< as given to track() (s)
  BodyEstimate object{};
  BodyEstimate gripper{};
  std::vector<TagObservation> tags;
};

class TagTracker {
 public:
  /// Throws std::invalid_argument when the configuration is not valid (validate()).
  explicit TagTracker(const TrackerConfig& config);
  ~TagTracker();
  TagTracker(const TagTracker&) = delete;
  TagTracker& operator=(const TagTracker&) = delete;

  /// Detects and estimates in `image` (the camera's resolution), captured at captureTime
  /// (s, CLOCK_MONOTONIC on the cell, simulated time in lock-step). A lost body keeps its
  /// previous pose (the hal's rule: a lost pose is the last estimate, not to be used).
  TrackResult track(const GrayImage& image, double captureTime);

  /// Forgets the previous poses (a new, unrelated scene: the next images are judged alone).
  void reset() noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace isc::visp
