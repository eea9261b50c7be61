#pragma once
// GrayImage ↔ vpImage<unsigned char> (the same row-major bytes) and vpCameraParameters
// from the configured intrinsics: for the parts of the tracker that hand images to ViSP.
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>

#include <cstring>

#include "tools/visp_tracker/gray_image.hpp"
#include "tools/visp_tracker/tracker_config.hpp"

namespace isc::visp {

inline void toVisp(const GrayImage& in, vpImage<unsigned char>& out) {
  out.resize(static_cast<unsigned>(in.height), static_cast<unsigned>(in.width));
  if (!in.pixels.empty()) std::memcpy(out.bitmap, in.pixels.data(), in.pixels.size());
}

inline GrayImage fromVisp(const vpImage<unsigned char>& in) {
  GrayImage out(static_cast<int>(in.getWidth()), static_cast<int>(in.getHeight()));
  if (!out.pixels.empty()) std::memcpy(out.pixels.data(), in.bitmap, out.pixels.size());
  return out;
}

inline vpCameraParameters cameraParameters(const CameraIntrinsics& k) {
  vpCameraParameters cam;
  if (k.withDistortion) {
    cam.initPersProjWithDistortion(k.px, k.py, k.u0, k.v0, k.kud, k.kdu);
  } else {
    cam.initPersProjWithoutDistortion(k.px, k.py, k.u0, k.v0);
  }
  return cam;
}

}  // namespace isc::visp
