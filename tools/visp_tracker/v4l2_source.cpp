// v4l2:/dev/videoN — the cell's camera through ViSP's vpV4l2Grabber. The capture time is
// the driver's buffer timestamp when it is on CLOCK_MONOTONIC (V4L2's usual clock, taken
// at the start of the exposure's readout): a timestamp further than a second from this
// machine's CLOCK_MONOTONIC (an old driver stamping CLOCK_REALTIME, or none) is not
// trusted and the frame is stamped when it is dequeued, later by the transfer time.
#include <sys/stat.h>
#include <sys/time.h>
#include <time.h>

#include <visp3/core/vpConfig.h>
#include <visp3/core/vpException.h>
#include <visp3/core/vpImage.h>
#if defined(VISP_HAVE_V4L2)
#include <visp3/sensor/vpV4l2Grabber.h>
#endif

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "tools/visp_tracker/frame_source.hpp"
#include "tools/visp_tracker/visp_image.hpp"

namespace isc::visp {
namespace {

double monotonicNow() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

#if defined(VISP_HAVE_V4L2)
class V4l2Source final : public FrameSource {
 public:
  V4l2Source(const std::string& device, const TrackerConfig& config) : device_(device), config_(config) {
    struct stat st {};
    if (::stat(device.c_str(), &st) != 0) {
      throw std::runtime_error("v4l2 camera " + device + ": " + std::strerror(errno) + " (is the camera connected?)");
    }
    if (!S_ISCHR(st.st_mode)) throw std::runtime_error("v4l2 camera " + device + ": not a character device");
    try {
      grabber_.setDevice(device);
      grabber_.setScale(1);
      grabber_.setWidth(static_cast<unsigned>(config.camera.width));
      grabber_.setHeight(static_cast<unsigned>(config.camera.height));
      grabber_.open(image_);
    } catch (const vpException& e) {
      throw std::runtime_error("v4l2 camera " + device + ": cannot open it (" + e.getStringMessage() + ")");
    }
    if (static_cast<int>(image_.getWidth()) != config.camera.width ||
        static_cast<int>(image_.getHeight()) != config.camera.height) {
      throw std::runtime_error("v4l2 camera " + device + ": delivers " + std::to_string(image_.getWidth()) + "x" +
                               std::to_string(image_.getHeight()) + " px, the intrinsics are for " +
                               std::to_string(config.camera.width) + "x" + std::to_string(config.camera.height));
    }
  }

  SourceStatus next(Frame& frame) override {
    timeval stamp{};
    try {
      grabber_.acquire(image_, stamp);
    } catch (const vpException& e) {
      throw std::runtime_error("v4l2 camera " + device_ + ": acquisition failed (" + e.getStringMessage() + ")");
    }
    const double now = monotonicNow();
    const double driver = static_cast<double>(stamp.tv_sec) + 1e-6 * static_cast<double>(stamp.tv_usec);
    frame.sourceTime = driver;
    if (driver > 0.0 && now - driver >= 0.0 && now - driver < 1.0) {
      frame.captureTime = driver;
    } else {
      if (!warned_) {
        std::fprintf(stderr, "isc-visp-tracker: %s stamps frames %.3f s from CLOCK_MONOTONIC: stamping on arrival\n",
                     device_.c_str(), now - driver);
        warned_ = true;
      }
      frame.captureTime = now;
    }
    frame.image = fromVisp(image_);
    frame.truth.reset();
    return SourceStatus::kFrame;
  }

  std::string describe() const override { return "v4l2:" + device_; }

 private:
  std::string device_;
  TrackerConfig config_;
  vpV4l2Grabber grabber_;
  vpImage<unsigned char> image_;
  bool warned_ = false;
};
#endif

}  // namespace

std::unique_ptr<FrameSource> openV4l2Source(const std::string& device, const TrackerConfig& config) {
#if defined(VISP_HAVE_V4L2)
  return std::make_unique<V4l2Source>(device, config);
#else
  (void)config;
  throw std::runtime_error("v4l2 camera " + device + ": this ViSP was built without V4L2 support");
#endif
}

}  // namespace isc::visp
