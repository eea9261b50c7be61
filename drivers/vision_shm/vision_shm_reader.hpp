#pragma once
// hal::VisionPoseSource reading the shared-memory record the ViSP process publishes
// through isc_vision_writer.h. The segment is mapped read-only once at construction;
// latest() makes no system call, never blocks (bounded seqlock retries) and never
// allocates.
#include <cstdint>
#include <string>

#include "drivers/vision_shm/vision_shm_record.hpp"
#include "hal/vision_pose_source.hpp"

namespace isc::drivers {

struct VisionShmReaderConfig {
  std::string name = "/isc_vision";   ///< POSIX shm name (starts with '/')
  int maxAttempts = 16;               ///< seqlock copies per latest() at most, >= 1
  double quaternionTolerance = 1e-6;  ///< accepted | |q| - 1 |
};

struct VisionShmCounters {
  std::uint64_t reads = 0;
  std::uint64_t newSamples = 0;
  std::uint64_t retries = 0;    ///< extra seqlock attempts (writer busy or copy torn)
  std::uint64_t busy = 0;       ///< reads that gave up after maxAttempts
  std::uint64_t badHeader = 0;  ///< magic / version / layout mismatch
  std::uint64_t badChecksum = 0;
  std::uint64_t nonFinite = 0;
  std::uint64_t notUnitQuaternion = 0;
  std::uint64_t badQuality = 0;
  std::uint64_t writerRestarts = 0;  ///< sequence went backwards (a new writer session): accepted
};

class VisionShmReader final : public hal::VisionPoseSource {
 public:
  /// Opens and maps the segment read-only. Throws std::runtime_error naming it when it
  /// does not exist, is too small, or is world-writable (start-up only).
  explicit VisionShmReader(const VisionShmReaderConfig& config);
  ~VisionShmReader() override;
  VisionShmReader(const VisionShmReader&) = delete;
  VisionShmReader& operator=(const VisionShmReader&) = delete;

  hal::VisionReading latest() noexcept override;
  const VisionShmCounters& counters() const noexcept { return counters_; }

 private:
  VisionShmReaderConfig config_;
  const vision_shm::Record* record_ = nullptr;
  hal::VisionReading last_{};
  VisionShmCounters counters_{};
};

}  // namespace isc::drivers
