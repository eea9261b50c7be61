#pragma once
// Telemetry without blocking: the loop writes one record per tick into a fixed ring
// of slots (memcpy and two atomic stores, no system call); a non-RT reader (isc-record,
// isc-sim) drains it. Each slot carries a sequence stamp, so a reader that is lapped
// detects it and counts the loss instead of reading a torn record. The ring holds the
// last `capacity` ticks: the same memory is the black box dumped on a safety stop.
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "firmware/telemetry/telemetry_record.hpp"

namespace isc {

inline constexpr std::uint32_t kTelemetryMagic = 0x54435349;  // "ISCT"
inline constexpr std::uint32_t kTelemetryVersion = 4;  // 2: deadline_misses, missed_periods; 3: img_*; 4: lambda_A*

struct TelemetrySlot {
  std::atomic<std::uint64_t> stamp{0};  ///< 2i+1 while record i is written, 2i+2 once complete
  TelemetryRecord record{};
};

struct TelemetryRingHeader {
  std::uint32_t magic = 0;
  std::uint32_t version = 0;
  std::uint32_t capacity = 0;     ///< slots
  std::uint32_t recordSize = 0;   ///< sizeof(TelemetryRecord), checked by readers
  std::atomic<std::uint64_t> written{0};        ///< records written so far
  std::atomic<std::uint64_t> safetyStops{0};    ///< incremented when a safety stop fires
  std::atomic<std::uint64_t> safetyStopTick{0}; ///< tick of the latest safety stop
  std::atomic<std::uint32_t> writerAlive{0};    ///< 1 while the firmware runs; 0 after a clean stop
};

static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the ring relies on lock-free atomics");

/// Bytes needed for a ring of `capacity` slots.
std::size_t telemetryRingBytes(std::uint32_t capacity) noexcept;

/// Writer side, used by the loop. Lays out the ring in `memory` (telemetryRingBytes).
class TelemetryWriter {
 public:
  TelemetryWriter() = default;
  /// `lost` (optional): raised by the shared-memory mapping's guard when the segment was
  /// truncated under the firmware (drivers/common/mapping_guard.hpp): the ring's memory is
  /// then private zero pages and nothing reaches a reader any more.
  TelemetryWriter(void* memory, std::uint32_t capacity, const std::atomic<bool>* lost = nullptr) noexcept;

  void push(const TelemetryRecord& record) noexcept;
  void markSafetyStop(std::uint64_t tick) noexcept;
  void markStopped() noexcept;
  std::uint64_t written() const noexcept { return header_ ? header_->written.load(std::memory_order_relaxed) : 0; }
  bool lost() const noexcept { return lost_ != nullptr && lost_->load(std::memory_order_relaxed); }

 private:
  TelemetryRingHeader* header_ = nullptr;
  TelemetrySlot* slots_ = nullptr;
  std::uint32_t capacity_ = 0;  ///< kept here: a header in zero pages must not divide by zero
  const std::atomic<bool>* lost_ = nullptr;
};

/// Reader side. Validates the header before use (another process wrote it).
class TelemetryReader {
 public:
  /// False (with reason) when the memory does not hold a ring this build can read.
  bool attach(const void* memory, std::size_t bytes, const char** reason) noexcept;

  /// Copies up to `max` new records (oldest first) into out; records overwritten
  /// before they were read are counted in lost().
  std::size_t drain(TelemetryRecord* out, std::size_t max) noexcept;

  /// The last min(capacity, written) records, oldest first, into out (capacity slots):
  /// the black box. Returns how many were consistent.
  std::size_t snapshot(TelemetryRecord* out, std::size_t max) const noexcept;

  std::uint64_t lost() const noexcept { return lost_; }
  /// The ring went backwards (its count fell below what was read: the segment was
  /// truncated or re-created under the reader): drain() returns nothing any more.
  bool broken() const noexcept { return broken_; }
  std::uint64_t safetyStops() const noexcept;
  std::uint64_t safetyStopTick() const noexcept;
  bool writerAlive() const noexcept;
  std::uint64_t written() const noexcept;
  std::uint32_t capacity() const noexcept { return capacity_; }
  /// Skip everything written so far (a reader that starts late).
  void skipToNow() noexcept { next_ = written(); }

 private:
  bool readSlot(std::uint64_t index, TelemetryRecord& out) const noexcept;

  const TelemetryRingHeader* header_ = nullptr;
  const TelemetrySlot* slots_ = nullptr;
  std::uint32_t capacity_ = 0;  ///< as validated at attach: the header is another process's memory
  std::uint64_t next_ = 0;
  std::uint64_t lost_ = 0;
  bool broken_ = false;
};

}  // namespace isc
