#include "tools/vision_sim/scene_relay.hpp"

#include <time.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <exception>

#include "drivers/vision_shm/isc_vision_writer.h"
#include "drivers/vision_shm/scene_truth_reader.hpp"

namespace isc::vision_sim {
namespace {

isc_vision_pose toRecord(const drivers::vision_shm::PoseValues& v) {
  isc_vision_pose p{};
  for (std::size_t i = 0; i < 3; ++i) p.p[i] = v.p[i];
  for (std::size_t i = 0; i < 4; ++i) p.q[i] = v.q[i];
  return p;
}

}  // namespace

int relayScene(const SceneRelayOptions& options, const volatile std::sig_atomic_t& stop) {
  char err[256] = {};
  isc_vision_writer* writer = isc_vision_writer_open_group(
      options.name.c_str(), 0640, options.group.empty() ? nullptr : options.group.c_str(), err, sizeof err);
  if (writer == nullptr) {
    std::fprintf(stderr, "isc-vision-sim: %s\n", err);
    return 1;
  }
  int code = 0;
  std::uint64_t relayed = 0;
  std::uint64_t refusedViews = 0;
  try {
    drivers::SceneTruthReaderConfig c;
    c.name = options.scene;
    drivers::SceneTruthReader reader(c);
    const double start = isc_vision_clock_now();
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    const long periodNs = std::lround(options.pollPeriod * 1e9);
    while (stop == 0 && (options.duration <= 0.0 || isc_vision_clock_now() - start < options.duration)) {
      drivers::SceneTruthReading r = reader.latest();
      if (r.status == drivers::SceneTruthStatus::kUntrusted) {
        if (reader.reopen()) r = reader.latest();  // the cell re-created its segment
      }
      if (r.status == drivers::SceneTruthStatus::kInvalid || r.status == drivers::SceneTruthStatus::kInconsistent) {
        ++refusedViews;  // nothing published: the firmware's vision ages, as with a tracker that lost the view
      }
      if (r.status == drivers::SceneTruthStatus::kNewSample) {
        const isc_vision_pose cMo = toRecord(r.truth.cTo);
        const isc_vision_pose cMg = toRecord(r.truth.cTg);
        if (isc_vision_writer_publish(writer, &cMo, r.truth.objectPresent ? ISC_VISION_OK : ISC_VISION_LOST, &cMg,
                                      r.truth.gripperPresent ? ISC_VISION_OK : ISC_VISION_LOST,
                                      r.truth.sceneTime) != 0) {
          std::fprintf(stderr, "isc-vision-sim: publish refused (view %llu at %.6f s)\n",
                       static_cast<unsigned long long>(r.truth.sequence), r.truth.sceneTime);
          code = 1;
          break;
        }
        ++relayed;
      }
      next.tv_nsec += periodNs;
      while (next.tv_nsec >= 1000000000L) {
        next.tv_nsec -= 1000000000L;
        ++next.tv_sec;
      }
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR && stop == 0) {
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isc-vision-sim: %s\n", e.what());
    code = 1;
  }
  std::printf("isc-vision-sim: relayed %llu views from %s to %s, %llu refused\n",
              static_cast<unsigned long long>(relayed), options.scene.c_str(), options.name.c_str(),
              static_cast<unsigned long long>(refusedViews));
  isc_vision_writer_close(writer, 0);
  return code;
}

}  // namespace isc::vision_sim
