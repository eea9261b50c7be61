#include "tools/visp_tracker/frame_source.hpp"

#include <stdexcept>

namespace isc::visp {

std::unique_ptr<FrameSource> openFrameSource(const std::string& spec, const TrackerConfig& config) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  const std::string where = colon == std::string::npos ? std::string() : spec.substr(colon + 1);
  if (colon == std::string::npos || where.empty()) {
    throw std::invalid_argument("source '" + spec + "': expected v4l2:/dev/videoN, images:DIR or sim:/SHM");
  }
  if (kind == "v4l2") return openV4l2Source(where, config);
  if (kind == "images") return openImageFolderSource(where, config);
  if (kind == "sim") return openSceneTruthSource(where, config);
  throw std::invalid_argument("source '" + spec + "': unknown kind '" + kind + "' (v4l2, images or sim)");
}

}  // namespace isc::visp
