#include "tools/visp_tracker/tracker_config.hpp"

#include <array>
#include <cmath>
#include <fstream>
#include <set>
#include <stdexcept>

#include "firmware/config/config_error.hpp"
#include "firmware/config/toml_reader.hpp"
#include "tools/visp_tracker/camera_intrinsics_file.hpp"

namespace isc::visp {
namespace {

/// tag36h11 holds 587 codes (AprilTag 3's family).
constexpr int kTag36h11Codes = 587;

/// Roll, pitch, yaw about the fixed x, y, z axes: R = Rz(yaw) Ry(pitch) Rx(roll), as
/// every pose in the project's configuration files (docs/configuration.md).
Mat3 rpyToRotation(const std::array<double, 3>& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Vec3::UnitZ()) * Eigen::AngleAxisd(rpy[1], Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Vec3::UnitX()))
      .toRotationMatrix();
}

TagSet readTagSet(TomlReader& root, const std::string& name) {
  TagSet set{name, {}};
  if (!root.has(name)) root.fail(name, "missing: the " + name + "'s tags ([[" + name + ".tag]])");
  TomlReader body = root.table(name);
  for (TomlReader& t : body.tables("tag")) {
    TagPlacement tag;
    tag.id = static_cast<int>(t.integer("id", 0, kTag36h11Codes - 1));
    tag.size = t.number("size_m", {0.005, 2.0});
    const std::array<double, 3> p = t.numbers<3>("position_m", {-2.0, 2.0});
    tag.fTt.p = Vec3(p[0], p[1], p[2]);
    tag.fTt.R = rpyToRotation(t.numbers<3>("rpy_rad", {-10.0, 10.0}));
    t.finish();
    set.tags.push_back(tag);
  }
  if (set.tags.empty()) body.fail("tag", "at least one [[" + name + ".tag]] is needed");
  body.finish();
  return set;
}

void readCamera(TomlReader& root, TrackerConfig& c) {
  TomlReader cam = root.table("camera");
  c.camera.width = static_cast<int>(cam.integer("width_px", 16, 8192));
  c.camera.height = static_cast<int>(cam.integer("height_px", 16, 8192));
  const std::string model = cam.choice("projection", {"without_distortion", "with_distortion"});
  const std::string name = cam.string("camera_name");
  std::string xml = cam.string("intrinsics_file");
  if (!xml.empty() && xml[0] != '/') xml = directoryOf(root.file()) + "/" + xml;
  c.rateHz = cam.numberOr("rate_hz", c.rateHz, {0.1, 1000.0});
  cam.finish();

  c.camera.withDistortion = model == "with_distortion";
  if (!std::ifstream(xml).good()) {
    throw ConfigError(root.file(), "camera.intrinsics_file", "cannot open '" + xml + "'");
  }
  // ViSP prints its own complaint on stderr; ours names the file, the camera and the model.
  if (!readCameraXml(xml, name, c.camera)) {
    throw ConfigError(root.file(), "camera.intrinsics_file",
                      "'" + xml + "' holds no camera '" + name + "' of " + std::to_string(c.camera.width) + "x" +
                          std::to_string(c.camera.height) + " px with the " + model + " model (vpXmlParserCamera)");
  }
}

}  // namespace

void validate(const TrackerConfig& c) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("tracker configuration: " + what); };
  const CameraIntrinsics& k = c.camera;
  if (!(k.px > 0.0) || !(k.py > 0.0) || !std::isfinite(k.u0) || !std::isfinite(k.v0) || k.width < 16 ||
      k.height < 16) {
    fail("the camera needs px, py > 0, a finite principal point and at least 16x16 pixels");
  }
  if (c.family != "tag36h11") fail("family '" + c.family + "': only tag36h11 is supported");
  if (!(c.maxReprojectionErrorPx > 0.0) || !(c.degradedReprojectionErrorPx > 0.0) ||
      c.degradedReprojectionErrorPx > c.maxReprojectionErrorPx) {
    fail("reprojection bounds: 0 < degraded <= max");
  }
  std::set<int> ids;
  for (const TagSet* set : {&c.object, &c.gripper}) {
    if (set->tags.empty()) fail("the " + set->name + " has no tag");
    for (const TagPlacement& t : set->tags) {
      if (t.id < 0 || t.id >= kTag36h11Codes) fail("tag id " + std::to_string(t.id) + " is not a tag36h11 code");
      if (!ids.insert(t.id).second) fail("tag id " + std::to_string(t.id) + " is used twice: a detection must name one tag");
      if (!(t.size > 0.0)) fail("tag " + std::to_string(t.id) + ": size must be > 0");
    }
  }
  const RenderSettings& r = c.render;
  if (r.supersampling < 1 || r.supersampling > 8 || r.blurSigmaPx < 0.0 || r.noiseStd < 0.0 || r.background < 0 ||
      r.background > 255 || r.black < 0 || r.white > 255 || r.black >= r.white) {
    fail("render: supersampling 1..8, blur and noise >= 0, grey levels 0..255 with black < white");
  }
  if (c.detector.quadDecimate < 1.0 || c.detector.threads < 1) fail("detector: quad_decimate >= 1, threads >= 1");
  if (!(c.rateHz > 0.0)) fail("camera rate must be > 0");
}

TrackerConfig loadTrackerConfig(const std::string& path) {
  TomlReader root = TomlReader::parseFile(path);
  TrackerConfig c;
  c.file = path;
  readCamera(root, c);

  TomlReader det = root.table("detector");
  c.family = det.choice("family", {"tag36h11"});
  c.detector.quadDecimate = det.numberOr("quad_decimate", c.detector.quadDecimate, {1.0, 8.0});
  c.detector.quadSigma = det.numberOr("quad_sigma", c.detector.quadSigma, {0.0, 5.0});
  c.detector.decodeSharpening = det.numberOr("decode_sharpening", c.detector.decodeSharpening, {0.0, 5.0});
  c.detector.threads = static_cast<int>(det.integerOr("threads", c.detector.threads, 1, 64));
  c.maxReprojectionErrorPx = det.number("max_reprojection_error_px", {0.01, 100.0});
  c.degradedReprojectionErrorPx = det.number("degraded_reprojection_error_px", {0.01, 100.0});
  if (c.degradedReprojectionErrorPx > c.maxReprojectionErrorPx) {
    det.fail("degraded_reprojection_error_px", "must not exceed max_reprojection_error_px");
  }
  det.finish();

  c.object = readTagSet(root, "object");
  c.gripper = readTagSet(root, "gripper");

  if (root.has("render")) {
    TomlReader r = root.table("render");
    c.render.supersampling = static_cast<int>(r.integerOr("supersampling", c.render.supersampling, 1, 8));
    c.render.blurSigmaPx = r.numberOr("blur_sigma_px", c.render.blurSigmaPx, {0.0, 10.0});
    c.render.noiseStd = r.numberOr("noise_std", c.render.noiseStd, {0.0, 100.0});
    c.render.background = static_cast<int>(r.integerOr("background", c.render.background, 0, 255));
    c.render.black = static_cast<int>(r.integerOr("black", c.render.black, 0, 254));
    c.render.white = static_cast<int>(r.integerOr("white", c.render.white, 1, 255));
    c.render.seed = static_cast<std::uint64_t>(r.integerOr("seed", 1, 0, 1L << 62));
    if (c.render.black >= c.render.white) r.fail("black", "must be darker than white");
    r.finish();
  }
  if (root.has("output")) {
    TomlReader o = root.table("output");
    c.overlayEvery = static_cast<int>(o.integerOr("overlay_every", c.overlayEvery, 0, 1000000));
    o.finish();
  }
  root.finish();
  try {
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(path, "", e.what());
  }
  return c;
}

}  // namespace isc::visp
