#include "tools/visp_tracker/body_pose_fit.hpp"

#include <visp3/core/vpException.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <visp3/core/vpPixelMeterConversion.h>
#include <visp3/core/vpPoint.h>
#include <visp3/vision/vpPose.h>

#include <cmath>
#include <limits>

#include "tools/visp_tracker/visp_pose_conversion.hpp"

namespace isc::visp {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

std::array<Vec3, 4> tagCorners(double size) noexcept {
  // vpDetectorAprilTag's default tag frame (z out of the face): corner 0 at (−s/2, −s/2),
  // then counter-clockwise as the detector reports them.
  const double h = 0.5 * size;
  return {Vec3(-h, -h, 0.0), Vec3(h, -h, 0.0), Vec3(h, h, 0.0), Vec3(-h, h, 0.0)};
}

double reprojectionRms(const vpHomogeneousMatrix& cMf, const std::vector<SeenTag>& tags, const vpCameraParameters& cam) {
  const Pose cTf = toPose(cMf);
  double sum = 0.0;
  int n = 0;
  for (const SeenTag& t : tags) {
    const std::array<Vec3, 4> corners = tagCorners(t.placement->size);
    for (std::size_t k = 0; k < 4; ++k) {
      const Vec3 c = cTf * (t.placement->fTt * corners[k]);
      if (!(c.z() > 0.0)) return kInfinity;  // a corner behind the camera: no fit at all
      double u = 0.0, v = 0.0;
      vpMeterPixelConversion::convertPoint(cam, c.x() / c.z(), c.y() / c.z(), u, v);
      const double du = u - t.observation->corners[k][0];
      const double dv = v - t.observation->corners[k][1];
      sum += du * du + dv * dv;
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sum / n) : kInfinity;
}

BodyEstimate fitBody(const std::vector<SeenTag>& tags, const vpCameraParameters& cam, const TrackerConfig& config,
                     const Pose& previous) {
  BodyEstimate e;
  e.pose = previous;
  if (tags.empty()) return e;
  const SeenTag* best = &tags.front();
  for (const SeenTag& t : tags) {
    if (t.observation->reprojectionErrorPx < best->observation->reprojectionErrorPx) best = &t;
  }
  const Pose single = best->observation->cTt * best->placement->fTt.inverse();
  auto settle = [&](const Pose& pose, double rms, int used, bool lowConfidence) {
    e.pose = pose;
    e.reprojectionErrorPx = rms;
    e.tagsUsed = used;
    e.quality = !lowConfidence && rms <= config.degradedReprojectionErrorPx ? hal::PoseQuality::kOk
                                                                      : hal::PoseQuality::kDegraded;
    return e;
  };
  // One tag whose two pose solutions both fit, with no previous pose to choose: degraded.
  if (tags.size() == 1) return settle(single, best->observation->reprojectionErrorPx, 1, best->observation->ambiguous);

  vpPose fit;
  for (const SeenTag& t : tags) {
    const std::array<Vec3, 4> corners = tagCorners(t.placement->size);
    for (std::size_t k = 0; k < 4; ++k) {
      const Vec3 f = t.placement->fTt * corners[k];
      vpPoint point(f.x(), f.y(), f.z());
      double x = 0.0, y = 0.0;
      vpPixelMeterConversion::convertPoint(cam, t.observation->corners[k][0], t.observation->corners[k][1], x, y);
      point.set_x(x);
      point.set_y(y);
      fit.addPoint(point);
    }
  }
  vpHomogeneousMatrix cMf = toHomogeneousMatrix(single);
  double rms = kInfinity;
  try {
    fit.computePose(vpPose::VIRTUAL_VS, cMf);  // starts from cMf
    rms = reprojectionRms(cMf, tags, cam);
  } catch (const vpException&) {
    rms = kInfinity;  // did not converge: the single tag below
  }
  if (!(rms <= config.maxReprojectionErrorPx)) {
    return settle(single, best->observation->reprojectionErrorPx, 1, true);
  }
  return settle(toPose(cMf), rms, static_cast<int>(tags.size()), false);
}

}  // namespace isc::visp
