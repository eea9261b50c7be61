// The C API of drivers/vision_shm/isc_vision_writer.h, written in C++ (extern "C").
#include "drivers/vision_shm/isc_vision_writer.h"

#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>

#include "drivers/vision_shm/vision_shm_record.hpp"
#include "drivers/vision_shm/writer_segment.hpp"

namespace vs = isc::drivers::vision_shm;

struct isc_vision_writer {
  vs::Record* record = nullptr;
  std::uint64_t sequence = 0;
  char name[256] = {};
};

extern "C" {

isc_vision_writer* isc_vision_writer_open(const char* name, unsigned mode, char* err, size_t err_size) {
  return isc_vision_writer_open_group(name, mode, nullptr, err, err_size);
}

isc_vision_writer* isc_vision_writer_open_group(const char* name, unsigned mode, const char* group, char* err,
                                                size_t err_size) {
  void* p = vs::openWriterSegment("vision", name, mode, group, sizeof(vs::Record), err, err_size);
  if (p == nullptr) return nullptr;
  // malloc, not new: a C program links this library without libstdc++.
  void* storage = std::malloc(sizeof(isc_vision_writer));
  if (storage == nullptr) {
    ::munmap(p, sizeof(vs::Record));
    vs::describeFailure(err, err_size, "vision", name, "out of memory", 0);
    return nullptr;
  }
  auto* w = new (storage) isc_vision_writer;
  w->record = static_cast<vs::Record*>(p);
  std::memcpy(w->name, name, std::strlen(name) + 1);
  w->sequence = vs::adoptRecord(*w->record, vs::kHeaderWord, vs::kSequence);
  return w;
}

int isc_vision_writer_publish(isc_vision_writer* w, const isc_vision_pose* cMo, int cMo_quality,
                              const isc_vision_pose* cMg, int cMg_quality, double capture_time) {
  if (w == nullptr || cMo == nullptr || cMg == nullptr || !std::isfinite(capture_time)) return -1;
  if (cMo_quality < ISC_VISION_OK || cMo_quality > ISC_VISION_LOST || cMg_quality < ISC_VISION_OK ||
      cMg_quality > ISC_VISION_LOST) {
    return -1;
  }
  vs::Values v;
  if (!vs::copyPose(cMo, v.cTo) || !vs::copyPose(cMg, v.cTg)) return -1;
  v.captureTime = capture_time;
  v.sequence = w->sequence + 1;
  v.cToQuality = static_cast<std::uint8_t>(cMo_quality);
  v.cTgQuality = static_cast<std::uint8_t>(cMg_quality);
  vs::Words words{};
  vs::pack(v, words);
  vs::writeRecord(*w->record, words);
  w->sequence = v.sequence;
  return 0;
}

uint64_t isc_vision_writer_sequence(const isc_vision_writer* w) {
  return w != nullptr ? w->sequence : 0;
}

void isc_vision_writer_close(isc_vision_writer* w, int unlink_segment) {
  if (w == nullptr) return;
  ::munmap(w->record, sizeof(vs::Record));
  if (unlink_segment != 0) ::shm_unlink(w->name);
  w->~isc_vision_writer();
  std::free(w);
}

double isc_vision_clock_now(void) {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // extern "C"
