#include "tools/visp_tracker/tag_tracker.hpp"

#include <visp3/core/vpImage.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/detection/vpDetectorAprilTag.h>

#include <cmath>
#include <map>
#include <utility>
#include <stdexcept>
#include <string>

#include "tools/visp_tracker/body_pose_fit.hpp"
#include "tools/visp_tracker/visp_image.hpp"
#include "tools/visp_tracker/visp_pose_conversion.hpp"

namespace isc::visp {

/// AprilTag reports corners with pixel i spanning [i, i + 1) (its centre at i + 0.5);
/// ViSP's camera model, its calibration and the renderer put pixel centres at integers.
/// ViSP 3.5 passes the corners on unchanged, which shifts every pose by half a pixel
/// (0.75 mm at 0.6 m with px = 400). Corners are moved into ViSP's convention here, and
/// getPose is given a principal point moved by the same half pixel, which is the same.
constexpr double kAprilTagPixelCentre = 0.5;
/// Two pose solutions of one tag closer than this (rad) are the same answer.
constexpr double kDistinctSolutions = 0.05;

struct TagTracker::Impl {
  TrackerConfig config;
  vpCameraParameters cam;
  vpCameraParameters detectorCam;  ///< cam in AprilTag's pixel convention, for getPose
  vpDetectorAprilTag detector{vpDetectorAprilTag::TAG_36h11, vpDetectorAprilTag::HOMOGRAPHY_VIRTUAL_VS};
  vpImage<unsigned char> image;
  std::map<int, std::pair<TagOwner, const TagPlacement*>> byId;
  Pose lastObject{};
  Pose lastGripper{};
  bool objectTracked = false;   ///< the previous image gave the object a pose
  bool gripperTracked = false;
};

namespace {

double rotationAngle(const Mat3& a, const Mat3& b) {
  const double c = 0.5 * ((a.transpose() * b).trace() - 1.0);
  return std::acos(c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c));
}

}  // namespace

TagTracker::TagTracker(const TrackerConfig& config) : impl_(std::make_unique<Impl>()) {
  validate(config);
  Impl& m = *impl_;
  m.config = config;
  m.cam = cameraParameters(config.camera);
  CameraIntrinsics shifted = config.camera;
  shifted.u0 += kAprilTagPixelCentre;
  shifted.v0 += kAprilTagPixelCentre;
  m.detectorCam = cameraParameters(shifted);
  m.detector.setAprilTagQuadDecimate(static_cast<float>(config.detector.quadDecimate));
  m.detector.setAprilTagQuadSigma(static_cast<float>(config.detector.quadSigma));
  m.detector.setAprilTagDecodeSharpening(config.detector.decodeSharpening);
  m.detector.setAprilTagNbThreads(config.detector.threads);
  for (const TagPlacement& t : m.config.object.tags) m.byId[t.id] = {TagOwner::kObject, &t};
  for (const TagPlacement& t : m.config.gripper.tags) m.byId[t.id] = {TagOwner::kGripper, &t};
}

TagTracker::~TagTracker() = default;

void TagTracker::reset() noexcept {
  impl_->lastObject = impl_->lastGripper = Pose::identity();
  impl_->objectTracked = impl_->gripperTracked = false;
}

TrackResult TagTracker::track(const GrayImage& image, double captureTime) {
  Impl& m = *impl_;
  if (image.width != m.config.camera.width || image.height != m.config.camera.height) {
    throw std::invalid_argument("tracker: a " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                                " image from a camera configured " + std::to_string(m.config.camera.width) + "x" +
                                std::to_string(m.config.camera.height));
  }
  toVisp(image, m.image);
  TrackResult result;
  result.captureTime = captureTime;
  m.detector.detect(m.image);
  const std::vector<int> ids = m.detector.getTagsId();
  result.tags.resize(ids.size());
  std::map<int, std::size_t> bestOfId;  // an id seen twice: only its better fit counts
  for (std::size_t i = 0; i < ids.size(); ++i) {
    TagObservation& o = result.tags[i];
    o.id = ids[i];
    const std::vector<vpImagePoint> polygon = m.detector.getPolygon(i);
    for (std::size_t k = 0; k < 4 && k < polygon.size(); ++k) {
      o.corners[k] = {polygon[k].get_u() - kAprilTagPixelCentre, polygon[k].get_v() - kAprilTagPixelCentre};
    }
    const auto known = m.byId.find(o.id);
    if (known == m.byId.end()) continue;  // not one of ours: reported, never used
    o.owner = known->second.first;
    const TagPlacement& placement = *known->second.second;
    // A planar tag's pose has two solutions (the tag tilted one way or the other about the
    // line of sight); a tag seen small or nearly face-on can fit both within the noise.
    // Then the one nearer where the body was in the previous image wins (tracking), and
    // without that the better fit, flagged ambiguous (its body is degraded).
    vpHomogeneousMatrix cMt, cMt2;
    if (!m.detector.getPose(i, placement.size, m.detectorCam, cMt, &cMt2)) continue;
    const TagPlacement atOrigin{placement.id, placement.size, Pose::identity()};
    const std::vector<SeenTag> alone{{&o, &atOrigin}};
    Pose first = toPose(cMt), second = toPose(cMt2);
    double e1 = reprojectionRms(cMt, alone, m.cam), e2 = reprojectionRms(cMt2, alone, m.cam);
    if (e2 < e1) {
      std::swap(first, second);
      std::swap(e1, e2);
    }
    o.cTt = first;
    o.reprojectionErrorPx = e1;
    const bool bothFit = e2 <= m.config.maxReprojectionErrorPx && rotationAngle(first.R, second.R) > kDistinctSolutions;
    if (bothFit) {
      const bool tracked = o.owner == TagOwner::kObject ? m.objectTracked : m.gripperTracked;
      if (tracked) {
        const Pose predicted = (o.owner == TagOwner::kObject ? m.lastObject : m.lastGripper) * placement.fTt;
        if (rotationAngle(second.R, predicted.R) < rotationAngle(first.R, predicted.R)) {
          o.cTt = second;
          o.reprojectionErrorPx = e2;
        }
      } else {
        o.ambiguous = true;
      }
    }
    o.accepted = o.reprojectionErrorPx <= m.config.maxReprojectionErrorPx;
    if (!o.accepted) continue;
    const auto seen = bestOfId.find(o.id);
    if (seen == bestOfId.end()) {
      bestOfId[o.id] = i;
    } else if (o.reprojectionErrorPx < result.tags[seen->second].reprojectionErrorPx) {
      result.tags[seen->second].accepted = false;
      seen->second = i;
    } else {
      o.accepted = false;
    }
  }
  std::vector<SeenTag> objectTags, gripperTags;
  for (const TagObservation& o : result.tags) {
    if (!o.accepted) continue;
    (o.owner == TagOwner::kObject ? objectTags : gripperTags).push_back({&o, m.byId.at(o.id).second});
  }
  result.object = fitBody(objectTags, m.cam, m.config, m.lastObject);
  result.gripper = fitBody(gripperTags, m.cam, m.config, m.lastGripper);
  m.lastObject = result.object.pose;
  m.lastGripper = result.gripper.pose;
  m.objectTracked = result.object.quality != hal::PoseQuality::kLost;
  m.gripperTracked = result.gripper.quality != hal::PoseQuality::kLost;
  return result;
}

}  // namespace isc::visp
