#pragma once
// What the ViSP tag tracker is told (docs/vision.md, "Configuration"): the camera's
// intrinsics and resolution, the AprilTag family, the two tag sets (object o, gripper g:
// each tag's id, size and pose in its body's frame), the reprojection-error bounds, and
// the rendering of the simulated camera (noise, blur, seed). Plain values, no ViSP type:
// the simulators include this without ViSP's headers.
#include <cstdint>
#include <string>
#include <vector>

#include "control/math/types.hpp"

namespace isc::visp {

/// The camera's pinhole model (vpCameraParameters): pixels. With distortion, kud maps
/// undistorted to distorted and kdu back (ViSP's perspectiveProjWithDistortion).
struct CameraIntrinsics {
  double px = 400.0;  ///< focal length / pixel width (px)
  double py = 400.0;  ///< focal length / pixel height (px)
  double u0 = 319.5;  ///< principal point, column (px; pixel centres at integers)
  double v0 = 239.5;  ///< principal point, row (px)
  bool withDistortion = false;
  double kud = 0.0;
  double kdu = 0.0;
  int width = 640;   ///< px
  int height = 480;  ///< px
};

/// One printed tag: `size` is the edge of its black square (ViSP's tag size, m); the tag
/// frame t has its origin at the square's centre, x to the right and y up the printed
/// tag, z out of its face (vpDetectorAprilTag's default frame); fTt is t in the body frame f.
struct TagPlacement {
  int id = 0;
  double size = 0.1;
  Pose fTt{};
};

/// The tags on one body (the object or the gripper), whose pose the tracker reports.
struct TagSet {
  std::string name;  ///< "object" or "gripper"
  std::vector<TagPlacement> tags;
};

/// vpDetectorAprilTag's settings (AprilTag 3's detector fields).
struct DetectorSettings {
  double quadDecimate = 1.0;  ///< 1: quads found at full resolution (small, far tags)
  double quadSigma = 0.0;     ///< Gaussian blur before quad finding (px)
  double decodeSharpening = 0.25;
  int threads = 1;  ///< 1 keeps the detections' order, so results are reproducible
};

/// The simulated camera's image formation (the `sim:` source, the accuracy sweep).
struct RenderSettings {
  int supersampling = 3;       ///< samples per pixel and axis (edges get partial coverage)
  double blurSigmaPx = 0.5;    ///< Gaussian optical blur (px, 0: none)
  double noiseStd = 2.0;       ///< additive Gaussian sensor noise (grey levels, 0: none)
  int background = 110;        ///< grey level where no tag is
  int black = 25;              ///< grey level of a tag's black cells
  int white = 235;             ///< grey level of a tag's white cells
  std::uint64_t seed = 1;      ///< the noise of frame k is drawn from (seed, k) only
};

struct TrackerConfig {
  std::string file;  ///< where it was read from (errors, provenance)
  CameraIntrinsics camera{};
  std::string family = "tag36h11";
  DetectorSettings detector{};
  double maxReprojectionErrorPx = 2.0;       ///< a tag or a set fitting worse is rejected (RMS over corners, px)
  double degradedReprojectionErrorPx = 1.0;  ///< a set fitting worse than this is reported degraded
  TagSet object{"object", {}};
  TagSet gripper{"gripper", {}};
  RenderSettings render{};
  double rateHz = 30.0;  ///< frames per second of the `sim:` source
  int overlayEvery = 30;  ///< --out: an image with the detections every N frames (0: none)
};

/// Reads the tracker's TOML file and the intrinsics file it names (vpXmlParserCamera's
/// XML, relative paths from the TOML file's folder). Throws isc::ConfigError naming the
/// file, the key and the problem: a missing or misspelt key, a value out of range, a tag
/// id used twice, a camera the XML file does not hold at the configured resolution.
TrackerConfig loadTrackerConfig(const std::string& path);

/// The checks loadTrackerConfig makes on the values, for configurations built in code
/// (tests, the simulators). Throws std::invalid_argument naming the problem.
void validate(const TrackerConfig& config);

}  // namespace isc::visp
