// The C API of drivers/vision_shm/isc_scene_truth.h, written in C++ (extern "C"). The
// segment is opened as the vision segment is (writer_segment.hpp).
#include "drivers/vision_shm/isc_scene_truth.h"

#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>

#include "drivers/vision_shm/scene_truth_record.hpp"
#include "drivers/vision_shm/writer_segment.hpp"

namespace st = isc::drivers::scene_truth;
namespace vs = isc::drivers::vision_shm;

struct isc_scene_truth_writer {
  st::Record* record = nullptr;
  std::uint64_t sequence = 0;
  char name[256] = {};
};

extern "C" {

isc_scene_truth_writer* isc_scene_truth_writer_open(const char* name, unsigned mode, const char* group, char* err,
                                                    size_t err_size) {
  void* p = vs::openWriterSegment("scene truth", name, mode, group, sizeof(st::Record), err, err_size);
  if (p == nullptr) return nullptr;
  // malloc, not new: a C program links this library without libstdc++.
  void* storage = std::malloc(sizeof(isc_scene_truth_writer));
  if (storage == nullptr) {
    ::munmap(p, sizeof(st::Record));
    vs::describeFailure(err, err_size, "scene truth", name, "out of memory", 0);
    return nullptr;
  }
  auto* w = new (storage) isc_scene_truth_writer;
  w->record = static_cast<st::Record*>(p);
  std::memcpy(w->name, name, std::strlen(name) + 1);
  w->sequence = vs::adoptRecord(*w->record, st::kHeaderWord, st::kSequence);
  return w;
}

int isc_scene_truth_publish(isc_scene_truth_writer* w, const isc_vision_pose* cMo, const isc_vision_pose* cMg,
                            unsigned present, double scene_time) {
  if (w == nullptr || cMo == nullptr || cMg == nullptr || !std::isfinite(scene_time)) return -1;
  if ((present & ~static_cast<unsigned>(ISC_SCENE_OBJECT | ISC_SCENE_GRIPPER)) != 0) return -1;
  st::Values v;
  if (!vs::copyPose(cMo, v.cTo) || !vs::copyPose(cMg, v.cTg)) return -1;
  v.sceneTime = scene_time;
  v.sequence = w->sequence + 1;
  v.objectPresent = (present & ISC_SCENE_OBJECT) != 0;
  v.gripperPresent = (present & ISC_SCENE_GRIPPER) != 0;
  st::Words words{};
  st::pack(v, words);
  isc::drivers::seqlockWrite(*w->record, words);
  w->sequence = v.sequence;
  return 0;
}

uint64_t isc_scene_truth_sequence(const isc_scene_truth_writer* w) { return w != nullptr ? w->sequence : 0; }

void isc_scene_truth_writer_close(isc_scene_truth_writer* w, int unlink_segment) {
  if (w == nullptr) return;
  ::munmap(w->record, sizeof(st::Record));
  if (unlink_segment != 0) ::shm_unlink(w->name);
  w->~isc_scene_truth_writer();
  std::free(w);
}

}  // extern "C"
