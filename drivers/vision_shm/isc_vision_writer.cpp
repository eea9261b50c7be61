// The C API of drivers/vision_shm/isc_vision_writer.h, written in C++ (extern "C").
#include "drivers/vision_shm/isc_vision_writer.h"

#include <fcntl.h>
#include <grp.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include "drivers/vision_shm/vision_shm_record.hpp"

namespace vs = isc::drivers::vision_shm;

struct isc_vision_writer {
  vs::Record* record = nullptr;
  std::uint64_t sequence = 0;
  char name[256] = {};
};

namespace {
void fail(char* err, std::size_t size, const char* name, const char* what, int code) {
  if (err != nullptr && size > 0) {
    std::snprintf(err, size, "vision shm %s: %s%s%s", name != nullptr ? name : "(null)", what, code != 0 ? ": " : "",
                  code != 0 ? std::strerror(code) : "");
  }
}

bool copyPose(const isc_vision_pose* in, vs::PoseValues& out) noexcept {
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
}  // namespace

extern "C" {

isc_vision_writer* isc_vision_writer_open(const char* name, unsigned mode, char* err, size_t err_size) {
  return isc_vision_writer_open_group(name, mode, nullptr, err, err_size);
}

isc_vision_writer* isc_vision_writer_open_group(const char* name, unsigned mode, const char* group, char* err,
                                                size_t err_size) {
  if (name == nullptr || name[0] != '/' || std::strlen(name) >= sizeof(isc_vision_writer::name)) {
    fail(err, err_size, name, "the name must start with '/' and be shorter than 255 characters", 0);
    return nullptr;
  }
  if ((mode & ~0777u) != 0 || (mode & 0002u) != 0) {
    fail(err, err_size, name, "refusing permission bits that are world-writable or not in 0777", 0);
    return nullptr;
  }
  const int fd = ::shm_open(name, O_CREAT | O_RDWR | O_CLOEXEC, static_cast<mode_t>(mode));
  if (fd < 0) {
    fail(err, err_size, name, "shm_open failed", errno);
    return nullptr;
  }
  // shm_open applies the umask; the parameter is the truth.
  if (::fchmod(fd, static_cast<mode_t>(mode)) != 0 || ::ftruncate(fd, sizeof(vs::Record)) != 0) {
    fail(err, err_size, name, "fchmod/ftruncate failed", errno);
    ::close(fd);
    return nullptr;
  }
  if (group != nullptr && group[0] != '\0') {
    char* end = nullptr;
    const unsigned long number = std::strtoul(group, &end, 10);
    gid_t gid = static_cast<gid_t>(number);
    if (end == group || *end != '\0') {
      {
        struct group g {};
        struct group* found = nullptr;
        char buffer[4096];
        if (::getgrnam_r(group, &g, buffer, sizeof buffer, &found) != 0 || found == nullptr) {
          fail(err, err_size, name, "no such group", 0);
          ::close(fd);
          return nullptr;
        }
        gid = found->gr_gid;
      }
    }
    if (::fchown(fd, static_cast<uid_t>(-1), gid) != 0) {
      fail(err, err_size, name, "cannot give the segment that group (is the writer a member?)", errno);
      ::close(fd);
      return nullptr;
    }
  }
  void* p = ::mmap(nullptr, sizeof(vs::Record), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) {
    fail(err, err_size, name, "mmap failed", errno);
    return nullptr;
  }
  // malloc, not new: a C program links this library without libstdc++.
  void* storage = std::malloc(sizeof(isc_vision_writer));
  if (storage == nullptr) {
    ::munmap(p, sizeof(vs::Record));
    fail(err, err_size, name, "out of memory", 0);
    return nullptr;
  }
  auto* w = new (storage) isc_vision_writer;
  w->record = static_cast<vs::Record*>(p);
  std::memcpy(w->name, name, std::strlen(name) + 1);
  vs::Record& r = *w->record;
  if (r.header.load(std::memory_order_relaxed) != vs::kHeaderWord) {
    // New (zero-filled) or foreign/old layout: start from an empty even record.
    r.seqlock.store(r.seqlock.load(std::memory_order_relaxed) | 1u, std::memory_order_relaxed);
    r.header.store(vs::kHeaderWord, std::memory_order_relaxed);
    r.seqlock.fetch_add(1, std::memory_order_release);
  } else {
    // Continue the sequence of the previous writer so readers see no restart.
    w->sequence = r.payload[vs::kSequence].load(std::memory_order_relaxed);
  }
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
  if (!copyPose(cMo, v.cTo) || !copyPose(cMg, v.cTg)) return -1;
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
