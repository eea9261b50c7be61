#pragma once
// A POSIX shared-memory segment, created or opened at start-up (may throw), mapped once
// and guarded against truncation by another process (mapping_guard.hpp); the loop only
// touches the mapped bytes.
#include <sys/types.h>

#include <atomic>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace isc::drivers {

/// SharedMemorySegment::create's error when the segment does not fit in /dev/shm (ENOSPC,
/// EFBIG while reserving it): a size problem, which the caller may name by its setting. Every
/// other failure is a plain std::runtime_error naming the step and the errno.
class SharedMemoryNoSpace : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Who may own a segment: the checks a reader makes before it trusts what is inside.
struct SegmentOwner {
  uid_t uid = static_cast<uid_t>(-1);  ///< -1: any
  gid_t gid = static_cast<gid_t>(-1);  ///< -1: any
};

class SharedMemorySegment {
 public:
  /// Creates (replacing a stale one) a segment of `bytes` with permissions `mode` (e.g.
  /// 0640; world-writable modes are refused) and, when `group` is not -1, that group (the
  /// readers' group, e.g. isc-record's). The space is reserved in the file system first
  /// (posix_fallocate), so a full /dev/shm is a clear error here, not a SIGBUS later.
  /// Throws SharedMemoryNoSpace when it does not fit, else std::runtime_error naming the
  /// segment, the step that failed and its errno (e.g. "cannot give it group 0 ... (EPERM: ...)").
  static SharedMemorySegment create(const std::string& name, std::size_t bytes, unsigned mode,
                                    gid_t group = static_cast<gid_t>(-1));
  /// Opens an existing segment read-only, checking it is a regular, non-world-writable
  /// segment of `owner` (-1 fields: not checked). Throws std::runtime_error naming it.
  static SharedMemorySegment openReadOnly(const std::string& name, const SegmentOwner& owner = {});

  SharedMemorySegment() = default;
  SharedMemorySegment(SharedMemorySegment&& other) noexcept;
  SharedMemorySegment& operator=(SharedMemorySegment&& other) noexcept;
  SharedMemorySegment(const SharedMemorySegment&) = delete;
  SharedMemorySegment& operator=(const SharedMemorySegment&) = delete;
  ~SharedMemorySegment();

  void* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  const std::string& name() const noexcept { return name_; }
  /// Raised when the segment was truncated under this mapping (its pages are zeros now).
  const std::atomic<bool>* truncatedFlag() const noexcept { return truncated_; }
  bool truncated() const noexcept { return truncated_ != nullptr && truncated_->load(std::memory_order_relaxed); }
  /// Removes the name (the creator does this on a clean stop).
  void unlink() noexcept;

 private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
  std::string name_;
  bool owner_ = false;
  const std::atomic<bool>* truncated_ = nullptr;
};

/// Bytes free in the file system behind POSIX shared memory (/dev/shm), or -1 if unknown.
long long sharedMemoryAvailable() noexcept;

}  // namespace isc::drivers
