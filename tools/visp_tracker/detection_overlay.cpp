#include "tools/visp_tracker/detection_overlay.hpp"

#include <visp3/core/vpColor.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpFont.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpImageConvert.h>
#include <visp3/core/vpImageDraw.h>
#include <visp3/core/vpImagePoint.h>
#include <visp3/core/vpRGBa.h>
#include <visp3/io/vpImageIo.h>

#include <cstdio>
#include <stdexcept>
#include <vector>

#include "tools/visp_tracker/visp_image.hpp"
#include "tools/visp_tracker/visp_pose_conversion.hpp"

namespace isc::visp {
namespace {

const char* qualityName(hal::PoseQuality q) {
  switch (q) {
    case hal::PoseQuality::kOk: return "ok";
    case hal::PoseQuality::kDegraded: return "degraded";
    case hal::PoseQuality::kLost: return "lost";
  }
  return "?";
}

double largestTag(const TagSet& set) {
  double size = 0.0;
  for (const TagPlacement& t : set.tags) size = t.size > size ? t.size : size;
  return size;
}

}  // namespace

void writeOverlay(const std::string& path, const GrayImage& image, const TrackResult& result,
                  const TrackerConfig& config) {
  vpImage<unsigned char> grey;
  toVisp(image, grey);
  vpImage<vpRGBa> I;
  vpImageConvert::convert(grey, I);
  const vpFont font(14, vpFont::GENERIC_MONOSPACE);
  for (const TagObservation& t : result.tags) {
    std::vector<vpImagePoint> polygon;
    for (const auto& c : t.corners) polygon.emplace_back(c[1], c[0]);
    const vpColor colour = t.accepted ? vpColor::green : vpColor::red;
    vpImageDraw::drawPolygon(I, polygon, colour, 2);
    char label[48];
    std::snprintf(label, sizeof label, "%d %.2fpx", t.id, t.reprojectionErrorPx);
    font.drawText(I, label, polygon[0], colour);
  }
  const vpCameraParameters cam = cameraParameters(config.camera);
  const BodyEstimate* bodies[2] = {&result.object, &result.gripper};
  const TagSet* sets[2] = {&config.object, &config.gripper};
  for (int b = 0; b < 2; ++b) {
    if (bodies[b]->quality == hal::PoseQuality::kLost || !(bodies[b]->pose.p.z() > 0.0)) continue;
    vpImageDraw::drawFrame(I, toHomogeneousMatrix(bodies[b]->pose), cam, largestTag(*sets[b]), vpColor::none, 2);
  }
  char status[160];
  std::snprintf(status, sizeof status, "t=%.3f  object %s %.2fpx  gripper %s %.2fpx", result.captureTime,
                qualityName(result.object.quality), result.object.reprojectionErrorPx,
                qualityName(result.gripper.quality), result.gripper.reprojectionErrorPx);
  font.drawText(I, status, vpImagePoint(4, 4), vpColor::yellow, vpColor::black);
  try {
    vpImageIo::write(I, path);
  } catch (const vpException& e) {
    throw std::runtime_error(path + ": cannot write the overlay (" + e.getStringMessage() + ")");
  }
}

}  // namespace isc::visp
