#pragma once
// `--out DIR/frames.csv`: one line per frame the tracker processed (docs/vision.md,
// "Outputs"). Columns: frame, source_time_s, capture_time_s, detection_time_s,
// latency_ms, ids_seen, ids_used, then for the object and the gripper: quality (0 ok,
// 1 degraded, 2 lost), x, y, z (m), qw, qx, qy, qz (qw >= 0), reprojection_px, tags, and —
// when the source knows the truth (sim:) — error_mm, error_deg (empty otherwise). Ids are
// separated by ';'. Numbers %.17g: the same run, the same bytes. Every write is checked.
#include <optional>
#include <string>

#include "tools/common/output_file.hpp"
#include "tools/visp_tracker/tag_scene_renderer.hpp"
#include "tools/visp_tracker/tag_tracker.hpp"

namespace isc::visp {

class FrameLog {
 public:
  /// Opens (truncates) `path` and writes the header. Throws std::runtime_error naming it.
  explicit FrameLog(const std::string& path);

  /// false once a write failed (error() says which file and why).
  bool write(long frame, double sourceTime, double detectionTime, const TrackResult& result,
             const std::optional<SceneTruth>& truth);
  bool close() { return file_.close(); }
  const std::string& error() const noexcept { return file_.error(); }

 private:
  tools::OutputFile file_;
};

/// Position (m) and rotation-angle (rad) differences between an estimate and the truth.
struct PoseError {
  double position = 0.0;
  double angle = 0.0;
};
PoseError poseError(const Pose& estimate, const Pose& truth) noexcept;

}  // namespace isc::visp
