#include "tools/visp_tracker/camera_intrinsics_file.hpp"

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpXmlParserCamera.h>

#include "tools/visp_tracker/visp_image.hpp"

namespace isc::visp {

bool readCameraXml(const std::string& path, const std::string& name, CameraIntrinsics& k) {
  vpCameraParameters parameters;
  const auto projection = k.withDistortion ? vpCameraParameters::perspectiveProjWithDistortion
                                           : vpCameraParameters::perspectiveProjWithoutDistortion;
  vpXmlParserCamera parser;
  try {
    if (parser.parse(parameters, path, name, projection, static_cast<unsigned>(k.width),
                     static_cast<unsigned>(k.height)) != vpXmlParserCamera::SEQUENCE_OK) {
      return false;
    }
  } catch (const vpException&) {  // an unreadable or malformed file
    return false;
  }
  k.px = parameters.get_px();
  k.py = parameters.get_py();
  k.u0 = parameters.get_u0();
  k.v0 = parameters.get_v0();
  if (k.withDistortion) {
    k.kud = parameters.get_kud();
    k.kdu = parameters.get_kdu();
  }
  return true;
}

bool writeCameraXml(const std::string& path, const std::string& name, const CameraIntrinsics& k) {
  vpXmlParserCamera parser;
  return parser.save(cameraParameters(k), path, name, static_cast<unsigned>(k.width), static_cast<unsigned>(k.height)) ==
         vpXmlParserCamera::SEQUENCE_OK;
}

}  // namespace isc::visp
