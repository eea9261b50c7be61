#pragma once
// The camera's intrinsics from the file ViSP's own calibration tools write
// (vpXmlParserCamera's XML: docs/vision.md, "The intrinsics file").
#include <string>

#include "tools/visp_tracker/tracker_config.hpp"

namespace isc::visp {

/// Fills k's px, py, u0, v0 (and kud, kdu when k.withDistortion) from the camera `name`
/// of k.width × k.height in `path`. False when the file holds no such camera.
bool readCameraXml(const std::string& path, const std::string& name, CameraIntrinsics& k);

/// Writes k as camera `name` into `path` (vpXmlParserCamera::save; tests, calibration
/// hand-over). False on failure.
bool writeCameraXml(const std::string& path, const std::string& name, const CameraIntrinsics& k);

}  // namespace isc::visp
