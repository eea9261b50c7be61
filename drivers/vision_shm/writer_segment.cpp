#include "drivers/vision_shm/writer_segment.hpp"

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

namespace isc::drivers::vision_shm {
namespace {

/// The group's id from a name or a number as text; false when there is no such group.
bool groupId(const char* group, gid_t& gid) noexcept {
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

void describeFailure(char* err, std::size_t size, const char* kind, const char* name, const char* what,
                     int code) noexcept {
  if (err != nullptr && size > 0) {
    std::snprintf(err, size, "%s shm %s: %s%s%s", kind, name != nullptr ? name : "(null)", what,
                  code != 0 ? ": " : "", code != 0 ? std::strerror(code) : "");
  }
}

void* openWriterSegment(const char* kind, const char* name, unsigned mode, const char* group, std::size_t size,
                        char* err, std::size_t errSize) noexcept {
  auto fail = [&](const char* what, int code) -> void* {
    describeFailure(err, errSize, kind, name, what, code);
    return nullptr;
  };
  if (name == nullptr || name[0] != '/' || std::strlen(name) >= 255) {
    return fail("the name must start with '/' and be shorter than 255 characters", 0);
  }
  if ((mode & ~0777u) != 0 || (mode & 0002u) != 0) {
    return fail("refusing permission bits that are world-writable or not in 0777", 0);
  }
  gid_t gid = static_cast<gid_t>(-1);
  if (group != nullptr && group[0] != '\0' && !groupId(group, gid)) return fail("no such group", 0);
  const int fd = ::shm_open(name, O_CREAT | O_RDWR | O_CLOEXEC, static_cast<mode_t>(mode));
  if (fd < 0) return fail("shm_open failed", errno);
  // shm_open applies the umask; the parameter is the truth.
  if (::fchmod(fd, static_cast<mode_t>(mode)) != 0 || ::ftruncate(fd, static_cast<off_t>(size)) != 0) {
    const int code = errno;
    ::close(fd);
    return fail("fchmod/ftruncate failed", code);
  }
  if (gid != static_cast<gid_t>(-1) && ::fchown(fd, static_cast<uid_t>(-1), gid) != 0) {
    const int code = errno;
    ::close(fd);
    return fail("cannot give the segment that group (is the writer a member?)", code);
  }
  void* p = ::mmap(nullptr, size, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  const int code = errno;
  ::close(fd);
  if (p == MAP_FAILED) return fail("mmap failed", code);
  return p;
}

bool copyPose(const isc_vision_pose* in, PoseValues& out) noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    if (!std::isfinite(in->p[i])) return false;
    out.p[i] = in->p[i];
  }
  for (std::size_t i = 0; i < 4; ++i) {
    if (!std::isfinite(in->q[i])) return false;
    out.q[i] = in->q[i];
  }
  return unitQuaternion(out, 1e-6);
}

}  // namespace isc::drivers::vision_shm
