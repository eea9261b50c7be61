#pragma once
// One body's pose from the tags of it the detector accepted (docs/vision.md, "Several tags
// on one body"): the best-fitting single tag's pose carried to the body frame starts a
// virtual-visual-servoing fit (vpPose) of the body's pose to every corner of every
// accepted tag; if that joint fit reprojects worse than the bound (tags that disagree: a
// misplaced tag, a bad detection), the single best tag is used and the pose is degraded.
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <array>
#include <vector>

#include "tools/visp_tracker/tag_tracker.hpp"

namespace isc::visp {

/// A tag of a body seen in the image: where its corners are and the placement that says
/// where they are on the body.
struct SeenTag {
  const TagObservation* observation = nullptr;
  const TagPlacement* placement = nullptr;
};

/// The four corners of a tag of edge `size` in its own frame, in ViSP's detection order.
std::array<Vec3, 4> tagCorners(double size) noexcept;

/// RMS distance (px) between the corners seen and those of the tags projected from cMf.
double reprojectionRms(const vpHomogeneousMatrix& cMf, const std::vector<SeenTag>& tags, const vpCameraParameters& cam);

/// The body's estimate from its accepted tags (none: lost, pose `previous`).
BodyEstimate fitBody(const std::vector<SeenTag>& tags, const vpCameraParameters& cam, const TrackerConfig& config,
                     const Pose& previous);

}  // namespace isc::visp
