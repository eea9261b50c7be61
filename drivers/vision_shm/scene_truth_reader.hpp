#pragma once
// Reads the scene-truth record a simulated cell publishes through isc_scene_truth.h (the
// ViSP tracker's `sim:` source). Trusted only when the segment is the configured
// writer's (owner uid and gid, not world-writable), checked when it is opened and on
// every re-open; every record is validated (header, CRC, finite, unit quaternions,
// presence bits) before use. latest() makes no system call and never blocks (bounded
// seqlock retries); a truncation under the mapping is survived (mapping_guard.hpp) and
// reported as `untrusted`. Not for the 1 kHz loop: reopen() is the caller's, between reads.
#include <sys/types.h>

#include <cstdint>
#include <memory>
#include <string>

#include "drivers/common/shared_memory.hpp"
#include "drivers/vision_shm/scene_truth_record.hpp"

namespace isc::drivers {

struct SceneTruthReaderConfig {
  std::string name = "/isc_scene_truth";  ///< POSIX shm name (starts with '/')
  int maxAttempts = 16;                   ///< seqlock copies per latest() at most, >= 1
  double quaternionTolerance = 1e-6;      ///< accepted | |q| - 1 |
  SegmentOwner writer{};                  ///< the only owner accepted (-1 fields: any)
};

enum class SceneTruthStatus : std::uint8_t {
  kNewSample,     ///< a sample new since the previous call that passed validation
  kNoNewSample,   ///< nothing new; `truth` is the previous sample
  kNoSample,      ///< nothing valid was ever read
  kInconsistent,  ///< the writer kept the record busy (or torn) for every bounded retry
  kInvalid,       ///< a consistent record failed validation
  kUntrusted,     ///< the segment was truncated under the mapping: nothing read
};

struct SceneTruthReading {
  SceneTruthStatus status = SceneTruthStatus::kNoSample;
  scene_truth::Values truth{};  ///< the last sample that passed validation (meaningful unless noSample)
};

struct SceneTruthCounters {
  std::uint64_t reads = 0;
  std::uint64_t newSamples = 0;
  std::uint64_t busy = 0;
  std::uint64_t badHeader = 0;
  std::uint64_t notYetWritten = 0;  ///< reads of a fresh segment whose writer has not stamped its header yet
  std::uint64_t badChecksum = 0;
  std::uint64_t nonFinite = 0;
  std::uint64_t notUnitQuaternion = 0;
  std::uint64_t badPresence = 0;
  std::uint64_t truncated = 0;
  std::uint64_t reopens = 0;
};

class SceneTruthReader {
 public:
  /// Opens and maps the segment read-only. Throws std::runtime_error naming it when it
  /// does not exist, is too small, is world-writable or not the configured writer's.
  explicit SceneTruthReader(const SceneTruthReaderConfig& config);
  /// Over a record in memory the caller owns (tests): no segment, no re-open.
  SceneTruthReader(const SceneTruthReaderConfig& config, const scene_truth::Record* record) noexcept;

  SceneTruthReading latest() noexcept;

  /// Re-opens the segment when the writer re-created it (another inode) or it was
  /// truncated, checking the owner again. Returns true when a new mapping is in use;
  /// throws std::runtime_error when the new segment is refused (its reason).
  bool reopen();

  const SceneTruthCounters& counters() const noexcept { return counters_; }

 private:
  struct Mapping {
    SharedMemorySegment segment;
    dev_t device = 0;
    ino_t inode = 0;
  };
  static std::unique_ptr<Mapping> open(const SceneTruthReaderConfig& config);

  SceneTruthReaderConfig config_;
  std::unique_ptr<Mapping> mapping_;
  const scene_truth::Record* record_ = nullptr;
  SceneTruthReading last_{};
  bool reopened_ = false;
  SceneTruthCounters counters_{};
};

}  // namespace isc::drivers
