#pragma once
// `--out`: the image with what the tracker found drawn on it, written as PNG. Drawn into
// the image itself with vpImageDraw and vpFont (no display: Debian's ViSP 3.5 has only
// X11 displays, and vpDisplay needs a window to draw into): accepted tags green with
// their id, rejected or foreign ones red, each body's frame (x red, y green, z blue).
#include <string>

#include "tools/visp_tracker/gray_image.hpp"
#include "tools/visp_tracker/tag_tracker.hpp"
#include "tools/visp_tracker/tracker_config.hpp"

namespace isc::visp {

/// Throws std::runtime_error naming the file when it cannot be written.
void writeOverlay(const std::string& path, const GrayImage& image, const TrackResult& result,
                  const TrackerConfig& config);

}  // namespace isc::visp
