#pragma once
// A POSIX shared-memory segment, created or opened at start-up (may throw), mapped
// once; the loop only touches the mapped bytes.
#include <cstddef>
#include <string>

namespace isc {

class SharedMemorySegment {
 public:
  /// Creates (replacing a stale one) a segment of `bytes` with permissions `mode`
  /// (e.g. 0640; world-writable modes are refused). Throws std::runtime_error naming it.
  static SharedMemorySegment create(const std::string& name, std::size_t bytes, unsigned mode);
  /// Opens an existing segment read-only. Throws std::runtime_error naming it.
  static SharedMemorySegment openReadOnly(const std::string& name);

  SharedMemorySegment() = default;
  SharedMemorySegment(SharedMemorySegment&& other) noexcept;
  SharedMemorySegment& operator=(SharedMemorySegment&& other) noexcept;
  SharedMemorySegment(const SharedMemorySegment&) = delete;
  SharedMemorySegment& operator=(const SharedMemorySegment&) = delete;
  ~SharedMemorySegment();

  void* data() const noexcept { return data_; }
  std::size_t size() const noexcept { return size_; }
  const std::string& name() const noexcept { return name_; }
  /// Removes the name (the creator does this on a clean stop).
  void unlink() noexcept;

 private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
  std::string name_;
  bool owner_ = false;
};

}  // namespace isc
