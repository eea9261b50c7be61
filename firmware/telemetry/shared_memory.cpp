#include "firmware/telemetry/shared_memory.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace isc {
namespace {

[[noreturn]] void fail(const std::string& name, const char* what) {
  throw std::runtime_error("shared memory " + name + ": " + what + " (" + std::strerror(errno) + ")");
}

}  // namespace

SharedMemorySegment SharedMemorySegment::create(const std::string& name, std::size_t bytes, unsigned mode) {
  if (name.size() < 2 || name[0] != '/' || name.find('/', 1) != std::string::npos) {
    throw std::runtime_error("shared memory " + name + ": name must be '/' followed by no further '/'");
  }
  if (mode & 0002) throw std::runtime_error("shared memory " + name + ": refusing a world-writable mode");
  shm_unlink(name.c_str());  // a stale segment from a crashed run
  const int fd = shm_open(name.c_str(), O_CREAT | O_EXCL | O_RDWR, static_cast<mode_t>(mode));
  if (fd < 0) fail(name, "shm_open failed");
  fchmod(fd, static_cast<mode_t>(mode));  // umask must not widen or narrow what config asked for
  if (ftruncate(fd, static_cast<off_t>(bytes)) != 0) {
    close(fd);
    fail(name, "ftruncate failed");
  }
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (p == MAP_FAILED) fail(name, "mmap failed");
  std::memset(p, 0, bytes);  // also prefaults every page before the loop starts
  SharedMemorySegment s;
  s.data_ = p;
  s.size_ = bytes;
  s.name_ = name;
  s.owner_ = true;
  return s;
}

SharedMemorySegment SharedMemorySegment::openReadOnly(const std::string& name) {
  const int fd = shm_open(name.c_str(), O_RDONLY, 0);
  if (fd < 0) fail(name, "shm_open failed (is the firmware running?)");
  struct stat st {};
  if (fstat(fd, &st) != 0) {
    close(fd);
    fail(name, "fstat failed");
  }
  void* p = mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_SHARED, fd, 0);
  close(fd);
  if (p == MAP_FAILED) fail(name, "mmap failed");
  SharedMemorySegment s;
  s.data_ = p;
  s.size_ = static_cast<std::size_t>(st.st_size);
  s.name_ = name;
  return s;
}

SharedMemorySegment::SharedMemorySegment(SharedMemorySegment&& o) noexcept
    : data_(std::exchange(o.data_, nullptr)), size_(std::exchange(o.size_, 0)), name_(std::move(o.name_)),
      owner_(std::exchange(o.owner_, false)) {}

SharedMemorySegment& SharedMemorySegment::operator=(SharedMemorySegment&& o) noexcept {
  if (this != &o) {
    this->~SharedMemorySegment();
    new (this) SharedMemorySegment(std::move(o));
  }
  return *this;
}

SharedMemorySegment::~SharedMemorySegment() {
  if (data_) munmap(data_, size_);
  data_ = nullptr;
}

void SharedMemorySegment::unlink() noexcept {
  if (owner_ && !name_.empty()) shm_unlink(name_.c_str());
  owner_ = false;
}

}  // namespace isc
