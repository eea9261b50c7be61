// isc-visp-sweep --config FILE [--body object|gripper] [--tag-size M] [--views N]
//                [--distances LIST] [--angles LIST] [--poses CSV] [--csv FILE]
//                [--out DIR] [--overlay-every N]
// The tracker's accuracy on the simulated camera's images against the true poses
// (docs/vision.md, "Accuracy"). Sweep: one tag of the body (its first, or --tag-size) at
// each distance and view angle (the angle between the tag's normal and the line of sight),
// N random views per cell (direction within the image, tilt azimuth, in-plane rotation,
// noise), rendered, tracked alone (no previous pose: a lone tag's two planar solutions are
// told apart by their fit only) and compared. Replay (--poses): the true cTo and cTg of a run
// (one line each: t, cTo x y z qw qx qy qz, cTg x y z qw qx qy qz), rendered with the whole
// configuration. Prints a Markdown table; --csv writes every view. With --poses, --out DIR
// also writes the tracker's own per-frame log (DIR/frames.csv, isc-visp-tracker's columns,
// with the errors against the truth) and an overlay every N frames (DIR/overlay_N.png).
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/config/config_error.hpp"
#include "tools/common/command_line.hpp"
#include "tools/common/output_file.hpp"
#include "tools/visp_tracker/detection_overlay.hpp"
#include "tools/visp_tracker/frame_log.hpp"
#include "tools/visp_tracker/pose_record.hpp"
#include "tools/visp_tracker/tag_scene_renderer.hpp"
#include "tools/visp_tracker/tag_tracker.hpp"

namespace {

using isc::Pose;
using isc::Vec3;
using Clock = std::chrono::steady_clock;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double i = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(i));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (i - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Cell {
  int views = 0;
  int detected = 0;
  std::vector<double> positionMm, angleDeg, trackMs, renderMs, lateralMm, depthMm;
};

std::vector<double> parseList(const std::string& s) {
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) v.push_back(std::stod(item));
  return v;
}

/// A tag of the body's frame at distance d (m) along a direction within the image, its
/// normal `angle` (rad) from the line of sight, turned about it by a random in-plane angle.
Pose view(double d, double angle, const isc::visp::CameraIntrinsics& k, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), turn(-M_PI, M_PI);
  // Within the middle 60 % of the image: a tag cut by the border is another experiment.
  const double x = 0.3 * unit(rng) * k.width / (2.0 * k.px);
  const double y = 0.3 * unit(rng) * k.height / (2.0 * k.py);
  const Vec3 sight = Vec3(x, y, 1.0).normalized();
  const Vec3 centre = d * sight;
  // The tag's normal (out of its face) looks back at the camera, tilted by `angle` about
  // an axis perpendicular to the line of sight, at a random azimuth.
  const Vec3 a = sight.unitOrthogonal();
  const Vec3 axis = Eigen::AngleAxisd(turn(rng), sight) * a;
  const Vec3 normal = Eigen::AngleAxisd(angle, axis) * (-sight);
  Eigen::Matrix3d R;
  const Vec3 xt = normal.unitOrthogonal();
  R.col(0) = Eigen::AngleAxisd(turn(rng), normal) * xt;
  R.col(2) = normal;
  R.col(1) = R.col(2).cross(R.col(0));
  return Pose{R, centre};
}

int sweep(isc::visp::TrackerConfig config, const std::string& body, double tagSize, int views,
          const std::vector<double>& distances, const std::vector<double>& anglesDeg, const std::string& csvPath) {
  isc::visp::TagSet& set = body == "gripper" ? config.gripper : config.object;
  isc::visp::TagPlacement tag = set.tags.front();
  if (tagSize > 0.0) tag.size = tagSize;
  tag.fTt = Pose::identity();
  set.tags = {tag};
  isc::visp::TagSceneRenderer renderer(config);
  isc::visp::TagTracker tracker(config);
  std::mt19937_64 rng(config.render.seed);
  std::optional<isc::tools::OutputFile> csv;
  if (!csvPath.empty()) {
    csv.emplace(csvPath);
    csv->write("distance_m,angle_deg,detected,position_error_mm,angle_error_deg,track_ms\n");
  }
  std::printf("%s tag %d, %.3f m, %dx%d px, px = %.1f, %d views per cell, supersampling %d, blur %.2f px, noise %.1f\n\n",
              body.c_str(), tag.id, tag.size, config.camera.width, config.camera.height, config.camera.px, views,
              config.render.supersampling, config.render.blurSigmaPx, config.render.noiseStd);
  std::printf("| distance (m) | view angle (deg) | detected | position error median / p95 (mm) | lateral / depth p95 (mm) | "
              "angle error median / p95 (deg) | track median / p95 (ms) |\n|---|---|---|---|---|---|---|\n");
  std::uint64_t frame = 0;
  Cell all;
  for (double d : distances) {
    for (double a : anglesDeg) {
      Cell cell;
      for (int v = 0; v < views; ++v) {
        isc::visp::SceneTruth truth;
        const Pose cTf = view(d, a * M_PI / 180.0, config.camera, rng);
        (body == "gripper" ? truth.cTg : truth.cTo) = cTf;
        (body == "gripper" ? truth.objectPresent : truth.gripperPresent) = false;
        const auto t0 = Clock::now();
        const isc::visp::GrayImage image = renderer.render(truth, frame++);
        const auto t1 = Clock::now();
        tracker.reset();  // every view is a new scene: judged on its image alone
        const isc::visp::TrackResult r = tracker.track(image, 0.0);
        const auto t2 = Clock::now();
        const isc::visp::BodyEstimate& e = body == "gripper" ? r.gripper : r.object;
        ++cell.views;
        cell.renderMs.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
        cell.trackMs.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
        const bool seen = e.quality != isc::hal::PoseQuality::kLost;
        double pe = NAN, ae = NAN;
        if (seen) {
          ++cell.detected;
          const isc::visp::PoseError err = isc::visp::poseError(e.pose, cTf);
          pe = 1e3 * err.position;
          ae = err.angle * 180.0 / M_PI;
          cell.positionMm.push_back(pe);
          cell.angleDeg.push_back(ae);
          const Vec3 sight = cTf.p.normalized();
          const double depth = (e.pose.p - cTf.p).dot(sight);
          cell.depthMm.push_back(1e3 * std::fabs(depth));
          cell.lateralMm.push_back(1e3 * ((e.pose.p - cTf.p) - depth * sight).norm());
        }
        if (csv) {
          char line[160];
          std::snprintf(line, sizeof line, "%.3f,%.1f,%d,%.6g,%.6g,%.4g\n", d, a, seen ? 1 : 0, pe, ae, cell.trackMs.back());
          csv->write(line);
        }
      }
      std::printf("| %.2f | %.0f | %d/%d | %.2f / %.2f | %.2f / %.2f | %.3f / %.3f | %.1f / %.1f |\n", d, a, cell.detected,
                  cell.views, quantile(cell.positionMm, 0.5), quantile(cell.positionMm, 0.95),
                  quantile(cell.lateralMm, 0.95), quantile(cell.depthMm, 0.95), quantile(cell.angleDeg, 0.5),
                  quantile(cell.angleDeg, 0.95), quantile(cell.trackMs, 0.5), quantile(cell.trackMs, 0.95));
      all.views += cell.views;
      all.detected += cell.detected;
      for (auto [to, from] : {std::pair{&all.positionMm, &cell.positionMm}, {&all.angleDeg, &cell.angleDeg},
                              {&all.trackMs, &cell.trackMs}, {&all.renderMs, &cell.renderMs}}) {
        to->insert(to->end(), from->begin(), from->end());
      }
    }
  }
  std::printf("\nall: detected %d/%d, position median %.2f p95 %.2f mm, angle median %.3f p95 %.3f deg, "
              "track median %.1f p95 %.1f ms, render median %.1f ms\n",
              all.detected, all.views, quantile(all.positionMm, 0.5), quantile(all.positionMm, 0.95),
              quantile(all.angleDeg, 0.5), quantile(all.angleDeg, 0.95), quantile(all.trackMs, 0.5),
              quantile(all.trackMs, 0.95), quantile(all.renderMs, 0.5));
  if (csv && !csv->close()) {
    std::fprintf(stderr, "isc-visp-sweep: %s\n", csv->error().c_str());
    return 1;
  }
  return 0;
}

Pose readPose(std::istream& in) {
  isc_vision_pose p{};
  for (double& v : p.p) in >> v;
  for (double& v : p.q) in >> v;
  return isc::visp::toPose(p);
}

int replay(const isc::visp::TrackerConfig& config, const std::string& posesPath, const std::string& csvPath,
           const std::string& outDir, long overlayEvery) {
  std::ifstream in(posesPath);
  if (!in) {
    std::fprintf(stderr, "isc-visp-sweep: cannot open %s\n", posesPath.c_str());
    return 1;
  }
  isc::visp::TagSceneRenderer renderer(config);
  isc::visp::TagTracker tracker(config);
  std::optional<isc::tools::OutputFile> csv;
  if (!csvPath.empty()) {
    csv.emplace(csvPath);
    csv->write("t,object_quality,object_error_mm,object_error_deg,gripper_quality,gripper_error_mm,gripper_error_deg,"
               "ids_used\n");
  }
  std::optional<isc::visp::FrameLog> log;
  if (!outDir.empty()) log.emplace(outDir + "/frames.csv");
  Cell bodies[2];
  std::uint64_t frame = 0;
  double lostObjectFor = 0.0, lostGripperFor = 0.0, longestObject = 0.0, longestGripper = 0.0, previous = NAN;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    double t = 0.0;
    s >> t;
    isc::visp::SceneTruth truth;
    truth.cTo = readPose(s);
    truth.cTg = readPose(s);
    if (!s) {
      std::fprintf(stderr, "isc-visp-sweep: %s: a line needs t and 14 numbers\n", posesPath.c_str());
      return 2;
    }
    const isc::visp::GrayImage image = renderer.render(truth, frame);
    const isc::visp::TrackResult r = tracker.track(image, t);
    if (log && !log->write(static_cast<long>(frame), t, t, r, truth)) {
      std::fprintf(stderr, "isc-visp-sweep: %s\n", log->error().c_str());
      return 1;
    }
    if (log && overlayEvery > 0 && frame % static_cast<std::uint64_t>(overlayEvery) == 0) {
      char file[64];
      std::snprintf(file, sizeof file, "/overlay_%06llu.png", static_cast<unsigned long long>(frame));
      isc::visp::writeOverlay(outDir + file, image, r, config);
    }
    ++frame;
    const double dt = std::isnan(previous) ? 0.0 : t - previous;
    previous = t;
    const isc::visp::BodyEstimate* e[2] = {&r.object, &r.gripper};
    const Pose* truthPose[2] = {&truth.cTo, &truth.cTg};
    double* lostFor[2] = {&lostObjectFor, &lostGripperFor};
    double* longest[2] = {&longestObject, &longestGripper};
    std::string row = std::to_string(t);
    for (int b = 0; b < 2; ++b) {
      ++bodies[b].views;
      row += ',' + std::to_string(static_cast<int>(e[b]->quality));
      if (e[b]->quality == isc::hal::PoseQuality::kLost) {
        *lostFor[b] += dt;
        *longest[b] = std::max(*longest[b], *lostFor[b]);
        row += ",,";
        continue;
      }
      *lostFor[b] = 0.0;
      ++bodies[b].detected;
      const isc::visp::PoseError err = isc::visp::poseError(e[b]->pose, *truthPose[b]);
      bodies[b].positionMm.push_back(1e3 * err.position);
      bodies[b].angleDeg.push_back(err.angle * 180.0 / M_PI);
      row += ',' + std::to_string(1e3 * err.position) + ',' + std::to_string(err.angle * 180.0 / M_PI);
    }
    std::string used;
    for (const isc::visp::TagObservation& o : r.tags) {
      if (o.accepted) used += (used.empty() ? "" : ";") + std::to_string(o.id);
    }
    if (csv) csv->write(row + ',' + used + '\n');
  }
  const char* names[2] = {"object", "gripper"};
  for (int b = 0; b < 2; ++b) {
    std::printf("%s: tracked in %d/%d frames (longest loss %.2f s), position error median %.2f p95 %.2f max %.2f mm, "
                "angle error median %.3f p95 %.3f max %.3f deg\n",
                names[b], bodies[b].detected, bodies[b].views, b == 0 ? longestObject : longestGripper,
                quantile(bodies[b].positionMm, 0.5), quantile(bodies[b].positionMm, 0.95),
                quantile(bodies[b].positionMm, 1.0), quantile(bodies[b].angleDeg, 0.5),
                quantile(bodies[b].angleDeg, 0.95), quantile(bodies[b].angleDeg, 1.0));
  }
  if (csv && !csv->close()) {
    std::fprintf(stderr, "isc-visp-sweep: %s\n", csv->error().c_str());
    return 1;
  }
  if (log && !log->close()) {
    std::fprintf(stderr, "isc-visp-sweep: %s\n", log->error().c_str());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The ViSP tracker's accuracy on the simulated camera's images against the true poses (docs/vision.md)."};
  isc::cli::configure(app, "isc-visp-sweep",
                      "Exit codes: 0 done; 1 a file could not be read or written; 2 bad arguments or configuration.");
  std::string config, body = "object", distances = "0.3,0.45,0.6,0.75,0.9,1.05,1.2", angles = "0,15,30,45,60",
                      poses, csvPath, outDir;
  double tagSize = 0.0;
  long overlayEvery = -1;
  int views = 30;
  app.add_option("--config", config, "Tracker configuration (TOML)")->required();
  app.add_option("--body", body, "Sweep the object's or the gripper's first tag (default object)")
      ->check(CLI::IsMember({"object", "gripper"}));
  app.add_option("--tag-size", tagSize, "Sweep a tag of this size instead (m)")->check(isc::cli::positive());
  app.add_option("--views", views, "Random views per distance and angle (default 30)")->check(CLI::Range(1, 100000));
  app.add_option("--distances", distances, "Distances (m), comma-separated");
  app.add_option("--angles", angles, "View angles (deg), comma-separated");
  app.add_option("--poses", poses, "Replay true poses from this file instead of sweeping");
  app.add_option("--csv", csvPath, "Write every view to this CSV");
  app.add_option("--out", outDir, "With --poses: write DIR/frames.csv (every frame) and DIR/overlay_N.png (every N frames)");
  app.add_option("--overlay-every", overlayEvery, "Frames between two overlays (default: the config's; 0: none)")
      ->check(isc::cli::atLeast(0));
  if (const auto code = isc::cli::parse(app, argc, argv)) return *code;
  isc::visp::TrackerConfig c;
  try {
    c = isc::visp::loadTrackerConfig(config);
  } catch (const isc::ConfigError& e) {
    std::fprintf(stderr, "isc-visp-sweep: %s\n", e.what());
    return isc::cli::kExitUsage;
  }
  try {
    if (!poses.empty()) return replay(c, poses, csvPath, outDir, overlayEvery >= 0 ? overlayEvery : c.overlayEvery);
    return sweep(c, body, tagSize, views, parseList(distances), parseList(angles), csvPath);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-visp-sweep: %s\n", e.what());
    return isc::cli::kExitFailure;
  }
}
