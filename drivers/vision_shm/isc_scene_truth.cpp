// The C API of drivers/vision_shm/isc_scene_truth.h, written in C++ (extern "C"). The
// segment is opened the way isc_vision_writer opens the vision segment (mode applied with
// fchmod, optional group, a foreign or old layout reset, the sequence continued).
#include "drivers/vision_shm/isc_scene_truth.h"

#include <fcntl.h>
#include <grp.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include "drivers/vision_shm/scene_truth_record.hpp"

namespace st = isc::drivers::scene_truth;

struct isc_scene_truth_writer {
  st::Record* record = nullptr;
  std::uint64_t sequence = 0;
  char name[256] = {};
};

namespace {

void fail(char* err, std::size_t size, const char* name, const char* what, int code) {
  if (err != nullptr && size > 0) {
    std::snprintf(err, size, "scene truth shm %s: %s%s%s", name != nullptr ? name : "(null)", what,
                  code != 0 ? ": " : "", code != 0 ? std::strerror(code) : "");
  }
}

bool copyPose(const isc_vision_pose* in, isc::drivers::vision_shm::PoseValues& out) noexcept {
  double n2 = 0.0;
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(in->p[i])) return false;
    out.p[static_cast<std::size_t>(i)] = in->p[i];
  }
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(in->q[i])) return false;
    out.q[static_cast<std::size_t>(i)] = in->q[i];
    n2 += in->q[i] * in->q[i];
  }
  return std::abs(std::sqrt(n2) - 1.0) <= 1e-6;
}

/// The group's id from a name or a number as text; false when there is no such group.
bool groupId(const char* group, gid_t& gid) {
  char* end = nullptr;
  const unsigned long number = std::strtoul(group, &end, 10);
  if (end != group && *end == '\0') {
    gid = static_cast<gid_t>(number);
    return true;
  }
  struct group g {};
  struct group* found = nullptr;
  char buffer[4096];
  if (::getgrnam_r(group, &g, buffer, sizeof buffer, &found) != 0 || found == nullptr) return false;
  gid = found->gr_gid;
  return true;
}

}  // namespace

extern "C" {

isc_scene_truth_writer* isc_scene_truth_writer_open(const char* name, unsigned mode, const char* group, char* err,
                                                    size_t err_size) {
  if (name == nullptr || name[0] != '/' || std::strlen(name) >= sizeof(isc_scene_truth_writer::name)) {
    fail(err, err_size, name, "the name must start with '/' and be shorter than 255 characters", 0);
    return nullptr;
  }
  if ((mode & ~0777u) != 0 || (mode & 0002u) != 0) {
    fail(err, err_size, name, "refusing permission bits that are world-writable or not in 0777", 0);
    return nullptr;
  }
  gid_t gid = static_cast<gid_t>(-1);
  if (group != nullptr && group[0] != '\0' && !groupId(group, gid)) {
    fail(err, err_size, name, "no such group", 0);
    return nullptr;
  }
  const int fd = ::shm_open(name, O_CREAT | O_RDWR | O_CLOEXEC, static_cast<mode_t>(mode));
  if (fd < 0) {
    fail(err, err_size, name, "shm_open failed", errno);
    return nullptr;
  }
  // shm_open applies the umask; the parameter is the truth.
  if (::fchmod(fd, static_cast<mode_t>(mode)) != 0 || ::ftruncate(fd, sizeof(st::Record)) != 0) {
    fail(err, err_size, name, "fchmod/ftruncate failed", errno);
    ::close(fd);
    return nullptr;
  }
  if (gid != static_cast<gid_t>(-1) && ::fchown(fd, static_cast<uid_t>(-1), gid) != 0) {
    fail(err, err_size, name, "cannot give the segment that group (is the writer a member?)", errno);
    ::close(fd);
    return nullptr;
  }
  void* p = ::mmap(nullptr, sizeof(st::Record), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) {
    fail(err, err_size, name, "mmap failed", errno);
    return nullptr;
  }
  // malloc, not new: a C program links this library without libstdc++.
  void* storage = std::malloc(sizeof(isc_scene_truth_writer));
  if (storage == nullptr) {
    ::munmap(p, sizeof(st::Record));
    fail(err, err_size, name, "out of memory", 0);
    return nullptr;
  }
  auto* w = new (storage) isc_scene_truth_writer;
  w->record = static_cast<st::Record*>(p);
  std::memcpy(w->name, name, std::strlen(name) + 1);
  st::Record& r = *w->record;
  if (r.header.load(std::memory_order_relaxed) != st::kHeaderWord) {
    // New (zero-filled) or foreign/old layout: start from an empty even record.
    r.seqlock.store(r.seqlock.load(std::memory_order_relaxed) | 1u, std::memory_order_relaxed);
    r.header.store(st::kHeaderWord, std::memory_order_relaxed);
    r.seqlock.fetch_add(1, std::memory_order_release);
  } else {
    // Continue the sequence of the previous writer so readers see no restart.
    w->sequence = r.payload[st::kSequence].load(std::memory_order_relaxed);
  }
  return w;
}

int isc_scene_truth_publish(isc_scene_truth_writer* w, const isc_vision_pose* cMo, const isc_vision_pose* cMg,
                            unsigned present, double scene_time) {
  if (w == nullptr || cMo == nullptr || cMg == nullptr || !std::isfinite(scene_time)) return -1;
  if ((present & ~static_cast<unsigned>(ISC_SCENE_OBJECT | ISC_SCENE_GRIPPER)) != 0) return -1;
  st::Values v;
  if (!copyPose(cMo, v.cTo) || !copyPose(cMg, v.cTg)) return -1;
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
