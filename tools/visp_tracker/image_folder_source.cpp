// images:DIR — recorded frames replayed (docs/vision.md, "Sources"): DIR/times.csv lists
// the frames in order, `file,capture_time_s` (a header line, then one PNG or PGM file
// name relative to DIR and its capture time in seconds per line, times increasing). The
// frames are replayed at their recorded spacing and published with the recorded clock
// moved onto this machine's CLOCK_MONOTONIC (the first frame now): the firmware checks
// capture times against its own clock, so a recording's old times would all be refused.
#include <time.h>

#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>
#include <visp3/io/vpImageIo.h>

#include <cerrno>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "tools/visp_tracker/frame_source.hpp"
#include "tools/visp_tracker/visp_image.hpp"

namespace isc::visp {
namespace {

struct RecordedFrame {
  std::string file;
  double time = 0.0;
};

std::vector<RecordedFrame> readTimes(const std::string& folder) {
  const std::string path = folder + "/times.csv";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("images " + folder + ": cannot open " + path + " (the frames' capture times)");
  std::string line;
  if (!std::getline(in, line) || line.rfind("file,capture_time_s", 0) != 0) {
    throw std::runtime_error(path + ": the first line must be the header 'file,capture_time_s'");
  }
  std::vector<RecordedFrame> frames;
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto comma = line.find(',');
    RecordedFrame f;
    f.file = line.substr(0, comma);
    char* end = nullptr;
    const std::string time = comma == std::string::npos ? std::string() : line.substr(comma + 1);
    f.time = std::strtod(time.c_str(), &end);
    if (f.file.empty() || time.empty() || *end != '\0' || !std::isfinite(f.time)) {
      throw std::runtime_error(path + ": line " + std::to_string(number) + ": expected FILE,SECONDS");
    }
    if (!frames.empty() && !(f.time > frames.back().time)) {
      throw std::runtime_error(path + ": line " + std::to_string(number) + ": capture times must increase");
    }
    frames.push_back(f);
  }
  if (frames.empty()) throw std::runtime_error(path + ": lists no frame");
  return frames;
}

double monotonicNow() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

class ImageFolderSource final : public FrameSource {
 public:
  ImageFolderSource(const std::string& folder, const TrackerConfig& config)
      : folder_(folder), config_(config), frames_(readTimes(folder)), start_(monotonicNow()) {}

  SourceStatus next(Frame& frame) override {
    if (index_ >= frames_.size()) return SourceStatus::kEnded;
    const RecordedFrame& f = frames_[index_++];
    const double due = start_ + (f.time - frames_.front().time);
    const double wait = due - monotonicNow();
    if (wait > 0.0) {
      timespec ts{static_cast<time_t>(wait), static_cast<long>((wait - std::floor(wait)) * 1e9)};
      while (::nanosleep(&ts, &ts) == -1 && errno == EINTR) {
      }
    }
    const std::string path = folder_ + "/" + f.file;
    try {
      vpImageIo::read(image_, path);
    } catch (const vpException& e) {
      throw std::runtime_error("images " + folder_ + ": cannot read " + path + " (" + e.getStringMessage() + ")");
    }
    if (static_cast<int>(image_.getWidth()) != config_.camera.width ||
        static_cast<int>(image_.getHeight()) != config_.camera.height) {
      throw std::runtime_error(path + ": " + std::to_string(image_.getWidth()) + "x" +
                               std::to_string(image_.getHeight()) + " px, the intrinsics are for " +
                               std::to_string(config_.camera.width) + "x" + std::to_string(config_.camera.height));
    }
    frame.image = fromVisp(image_);
    frame.sourceTime = f.time;
    frame.captureTime = due;
    frame.truth.reset();
    return SourceStatus::kFrame;
  }

  std::string describe() const override { return "images:" + folder_; }

 private:
  std::string folder_;
  TrackerConfig config_;
  std::vector<RecordedFrame> frames_;
  std::size_t index_ = 0;
  double start_;
  vpImage<unsigned char> image_;
};

}  // namespace

std::unique_ptr<FrameSource> openImageFolderSource(const std::string& folder, const TrackerConfig& config) {
  return std::make_unique<ImageFolderSource>(folder, config);
}

}  // namespace isc::visp
