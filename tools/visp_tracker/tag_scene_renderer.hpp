#pragma once
// The simulated camera (docs/vision.md, "The simulated camera"): the image the configured
// camera takes of the tagged object and gripper at their true poses. Each tag is its
// printed texture (libapriltag) on its plane, drawn by ViSP's vpImageSimulator (planes
// seen from behind are culled, farther tags drawn first), sampled `supersampling`² times
// per pixel so edges get partial coverage, blurred (optics) and given additive Gaussian
// noise (sensor). The noise of frame k comes from (seed, k) alone: the same truth and
// frame number give the same bytes, whatever was rendered before (lock-step runs).
// Only the tags are drawn: the bodies themselves neither show nor hide anything.
#include <cstdint>
#include <memory>

#include "control/math/types.hpp"
#include "tools/visp_tracker/gray_image.hpp"
#include "tools/visp_tracker/tracker_config.hpp"

namespace isc::visp {

/// What the camera sees, in its own frame c.
struct SceneTruth {
  Pose cTo{};  ///< object frame o in the camera frame (m)
  Pose cTg{};  ///< gripper frame g in the camera frame (m)
  bool objectPresent = true;
  bool gripperPresent = true;
};

class TagSceneRenderer {
 public:
  /// Throws std::invalid_argument when the configuration is not valid (validate()).
  explicit TagSceneRenderer(const TrackerConfig& config);
  ~TagSceneRenderer();
  TagSceneRenderer(const TagSceneRenderer&) = delete;
  TagSceneRenderer& operator=(const TagSceneRenderer&) = delete;

  /// Renders frame number `frame` of the scene into `image` (resized to the camera's).
  void render(const SceneTruth& truth, std::uint64_t frame, GrayImage& image);
  GrayImage render(const SceneTruth& truth, std::uint64_t frame);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace isc::visp
