#pragma once
// hal::VisionPoseSource reading the shared-memory record the ViSP process publishes
// through isc_vision_writer.h. latest() makes no system call, never blocks (bounded
// seqlock retries) and never allocates. The segment is trusted only when it is the
// configured writer's (owner uid and gid, not world-writable), checked when it is opened
// and on every re-open; a truncation under the mapping is survived (mapping_guard.hpp)
// and reported as `untrusted`. Re-opening (the writer re-created the segment, or it was
// truncated) is maintain()'s job, called outside the loop (the firmware's housekeeping
// thread); the new mapping reaches latest() through an atomic hand-over, no lock.
#include <atomic>
#include <cstdint>
#include <string>

#include "drivers/common/shared_memory.hpp"
#include "drivers/vision_shm/vision_shm_record.hpp"
#include "hal/vision_pose_source.hpp"

namespace isc::drivers {

struct VisionShmReaderConfig {
  std::string name = "/isc_vision";   ///< POSIX shm name (starts with '/')
  int maxAttempts = 16;               ///< seqlock copies per latest() at most, >= 1
  double quaternionTolerance = 1e-6;  ///< accepted | |q| - 1 |
  SegmentOwner writer{};              ///< the only owner accepted (-1 fields: any)
};

struct VisionShmCounters {
  std::uint64_t reads = 0;
  std::uint64_t newSamples = 0;
  std::uint64_t retries = 0;    ///< extra seqlock attempts (writer busy or copy torn)
  std::uint64_t busy = 0;       ///< reads that gave up after maxAttempts
  std::uint64_t badHeader = 0;  ///< magic / version / layout mismatch
  std::uint64_t notYetWritten = 0;  ///< reads of a fresh segment whose writer has not stamped its header yet
  std::uint64_t badChecksum = 0;
  std::uint64_t nonFinite = 0;
  std::uint64_t notUnitQuaternion = 0;
  std::uint64_t badQuality = 0;
  std::uint64_t writerRestarts = 0;  ///< sequence went backwards (a new writer session): accepted
  std::uint64_t truncated = 0;       ///< reads refused because the segment was truncated under the mapping
  std::uint64_t reopens = 0;         ///< new mappings handed over by maintain()
};

/// One mapping of the segment: the record and where it came from.
struct VisionMapping {
  SharedMemorySegment segment;
  dev_t device = 0;
  ino_t inode = 0;
};

class VisionShmReader final : public hal::VisionPoseSource {
 public:
  /// Opens and maps the segment read-only. Throws std::runtime_error naming it when it
  /// does not exist, is too small, is world-writable or not the configured writer's.
  explicit VisionShmReader(const VisionShmReaderConfig& config);
  /// Over a record in memory the caller owns (tests, fuzzing): no segment, no re-open.
  VisionShmReader(const VisionShmReaderConfig& config, const vision_shm::Record* record) noexcept;
  ~VisionShmReader() override;
  VisionShmReader(const VisionShmReader&) = delete;
  VisionShmReader& operator=(const VisionShmReader&) = delete;

  hal::VisionReading latest() noexcept override;

  /// Outside the loop (it makes system calls): releases a mapping the loop has let go of,
  /// and re-opens the segment when the writer re-created it or it was truncated, checking
  /// the owner again. Returns an error text when a re-open was refused (empty otherwise).
  std::string maintain();

  const VisionShmCounters& counters() const noexcept { return counters_; }

 private:
  VisionShmReaderConfig config_;
  const vision_shm::Record* record_ = nullptr;         ///< the loop's current record
  VisionMapping* mapping_ = nullptr;                   ///< the loop's current mapping (null: caller's memory)
  std::atomic<VisionMapping*> pending_{nullptr};       ///< maintain() → latest(): a new mapping
  std::atomic<VisionMapping*> retired_{nullptr};       ///< latest() → maintain(): the one to unmap
  std::atomic<VisionMapping*> current_{nullptr};       ///< what maintain() compares against
  hal::VisionReading last_{};
  bool reopened_ = false;
  VisionShmCounters counters_{};
};

}  // namespace isc::drivers
