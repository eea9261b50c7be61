#include "tools/visp_tracker/frame_log.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

#include "tools/visp_tracker/pose_record.hpp"

namespace isc::visp {
namespace {

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v == 0.0 ? 0.0 : v);
  return b;
}

std::string ids(const TrackResult& r, bool usedOnly) {
  std::string s;
  for (const TagObservation& t : r.tags) {
    if (usedOnly && !t.accepted) continue;
    if (!s.empty()) s += ';';
    s += std::to_string(t.id);
  }
  return s;
}

void body(std::string& line, const BodyEstimate& b, const Pose* truth) {
  const isc_vision_pose p = toRecord(b.pose);
  line += ',' + std::to_string(static_cast<int>(b.quality));
  for (double v : p.p) line += ',' + number(v);
  for (double v : p.q) line += ',' + number(v);
  line += ',' + number(b.reprojectionErrorPx) + ',' + std::to_string(b.tagsUsed);
  if (truth != nullptr && b.quality != hal::PoseQuality::kLost) {
    const PoseError e = poseError(b.pose, *truth);
    line += ',' + number(1e3 * e.position) + ',' + number(e.angle * 180.0 / M_PI);
  } else {
    line += ",,";
  }
}

}  // namespace

PoseError poseError(const Pose& estimate, const Pose& truth) noexcept {
  return {(estimate.p - truth.p).norm(), Eigen::AngleAxisd(truth.R.transpose() * estimate.R).angle()};
}

FrameLog::FrameLog(const std::string& path) : file_(path) {
  std::string header = "frame,source_time_s,capture_time_s,detection_time_s,latency_ms,ids_seen,ids_used";
  for (const char* b : {"object", "gripper"}) {
    for (const char* c : {"quality", "x", "y", "z", "qw", "qx", "qy", "qz", "reprojection_px", "tags", "error_mm",
                          "error_deg"}) {
      header += std::string(",") + b + "_" + c;
    }
  }
  if (!file_.write(header + "\n")) throw std::runtime_error(file_.error());
}

bool FrameLog::write(long frame, double sourceTime, double detectionTime, const TrackResult& r,
                     const std::optional<SceneTruth>& truth) {
  std::string line = std::to_string(frame) + ',' + number(sourceTime) + ',' + number(r.captureTime) + ',' +
                     number(detectionTime) + ',' + number(1e3 * (detectionTime - r.captureTime)) + ',' + ids(r, false) +
                     ',' + ids(r, true);
  body(line, r.object, truth ? &truth->cTo : nullptr);
  body(line, r.gripper, truth ? &truth->cTg : nullptr);
  return file_.write(line + "\n");
}

}  // namespace isc::visp
