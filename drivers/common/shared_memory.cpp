#include "drivers/common/shared_memory.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "drivers/common/mapping_guard.hpp"

namespace isc::drivers {
namespace {

/// "EPERM: Operation not permitted": the errno's name, which a reader can look up, and its text.
std::string describe(int err) {
  const char* symbol = strerrorname_np(err);
  return std::string(symbol != nullptr ? symbol : ("errno " + std::to_string(err)).c_str()) + ": " + std::strerror(err);
}

[[noreturn]] void fail(const std::string& name, const std::string& what, int err) {
  throw std::runtime_error("shared memory " + name + ": " + what + " (" + describe(err) + ")");
}

}  // namespace

long long sharedMemoryAvailable() noexcept {
  struct statvfs s {};
  if (::statvfs("/dev/shm", &s) != 0) return -1;
  return static_cast<long long>(s.f_bavail) * static_cast<long long>(s.f_frsize);
}

SharedMemorySegment SharedMemorySegment::create(const std::string& name, std::size_t bytes, unsigned mode,
                                                gid_t group) {
  if (name.size() < 2 || name[0] != '/' || name.find('/', 1) != std::string::npos) {
    throw std::runtime_error("shared memory " + name + ": name must be '/' followed by no further '/'");
  }
  if (mode & 0002) throw std::runtime_error("shared memory " + name + ": refusing a world-writable mode");
  shm_unlink(name.c_str());  // a stale segment from a crashed run
  const int fd = shm_open(name.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC, static_cast<mode_t>(mode));
  if (fd < 0) fail(name, "shm_open failed", errno);
  auto closeAndFail = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    shm_unlink(name.c_str());
    fail(name, what, err);
  };
  auto closeAndFailNoSpace = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    shm_unlink(name.c_str());
    throw SharedMemoryNoSpace("shared memory " + name + ": " + what + " (" + describe(err) + ")");
  };
  // umask must not widen or narrow what config asked for.
  if (fchmod(fd, static_cast<mode_t>(mode)) != 0) closeAndFail("fchmod failed");
  if (group != static_cast<gid_t>(-1) && fchown(fd, static_cast<uid_t>(-1), group) != 0) {
    closeAndFail("cannot give it group " + std::to_string(group) + " (is this user a member?)");
  }
  if (ftruncate(fd, static_cast<off_t>(bytes)) != 0) closeAndFail("ftruncate failed");
  // Reserve every page now: a tmpfs that runs full later would SIGBUS the loop on a write.
  if (const int rc = posix_fallocate(fd, 0, static_cast<off_t>(bytes)); rc != 0) {
    errno = rc;
    const std::string what = "cannot reserve " + std::to_string(bytes) + " bytes in /dev/shm (" +
                             std::to_string(sharedMemoryAvailable()) + " bytes free)";
    if (rc == ENOSPC || rc == EFBIG) closeAndFailNoSpace(what);
    closeAndFail(what);
  }
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  if (p == MAP_FAILED) closeAndFail("mmap failed");
  ::close(fd);
  std::memset(p, 0, bytes);  // also prefaults every page before the loop starts
  SharedMemorySegment s;
  s.data_ = p;
  s.size_ = bytes;
  s.name_ = name;
  s.owner_ = true;
  s.truncated_ = MappingGuard::watch(p, bytes, PROT_READ | PROT_WRITE);
  return s;
}

SharedMemorySegment SharedMemorySegment::openReadOnly(const std::string& name, const SegmentOwner& owner) {
  const int fd = shm_open(name.c_str(), O_RDONLY | O_CLOEXEC, 0);
  if (fd < 0) fail(name, "shm_open failed (is the firmware running?)", errno);
  struct stat st {};
  if (fstat(fd, &st) != 0) {
    const int err = errno;
    close(fd);
    fail(name, "fstat failed", err);
  }
  auto refuse = [&](const std::string& why) {
    close(fd);
    throw std::runtime_error("shared memory " + name + ": " + why);
  };
  if (!S_ISREG(st.st_mode)) refuse("not a regular segment");
  if (st.st_mode & S_IWOTH) refuse("refusing a world-writable segment");
  if (owner.uid != static_cast<uid_t>(-1) && st.st_uid != owner.uid) {
    refuse("owned by uid " + std::to_string(st.st_uid) + ", not the expected " + std::to_string(owner.uid));
  }
  if (owner.gid != static_cast<gid_t>(-1) && st.st_gid != owner.gid) {
    refuse("group " + std::to_string(st.st_gid) + ", not the expected " + std::to_string(owner.gid));
  }
  if (st.st_size <= 0) refuse("empty");
  void* p = mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_SHARED, fd, 0);
  const int err = errno;
  close(fd);
  if (p == MAP_FAILED) fail(name, "mmap failed", err);
  SharedMemorySegment s;
  s.data_ = p;
  s.size_ = static_cast<std::size_t>(st.st_size);
  s.name_ = name;
  s.truncated_ = MappingGuard::watch(p, s.size_, PROT_READ);
  return s;
}

SharedMemorySegment::SharedMemorySegment(SharedMemorySegment&& o) noexcept
    : data_(std::exchange(o.data_, nullptr)),
      size_(std::exchange(o.size_, 0)),
      name_(std::move(o.name_)),
      owner_(std::exchange(o.owner_, false)),
      truncated_(std::exchange(o.truncated_, nullptr)) {}

SharedMemorySegment& SharedMemorySegment::operator=(SharedMemorySegment&& o) noexcept {
  if (this != &o) {
    this->~SharedMemorySegment();
    new (this) SharedMemorySegment(std::move(o));
  }
  return *this;
}

SharedMemorySegment::~SharedMemorySegment() {
  if (data_) {
    MappingGuard::unwatch(data_);
    munmap(data_, size_);
  }
  data_ = nullptr;
}

void SharedMemorySegment::unlink() noexcept {
  if (owner_ && !name_.empty()) shm_unlink(name_.c_str());
  owner_ = false;
}

}  // namespace isc::drivers
