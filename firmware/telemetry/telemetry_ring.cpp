#include "firmware/telemetry/telemetry_ring.hpp"

#include <cstring>
#include <new>

namespace isc {
namespace {

constexpr std::size_t headerBytes() noexcept {
  // Slots start on a cache line so a slot never shares one with the header.
  return (sizeof(TelemetryRingHeader) + 63) / 64 * 64;
}

}  // namespace

std::size_t telemetryRingBytes(std::uint32_t capacity) noexcept {
  return headerBytes() + static_cast<std::size_t>(capacity) * sizeof(TelemetrySlot);
}

TelemetryWriter::TelemetryWriter(void* memory, std::uint32_t capacity, const std::atomic<bool>* lost) noexcept
    : capacity_(capacity), lost_(lost) {
  auto* bytes = static_cast<unsigned char*>(memory);
  header_ = new (bytes) TelemetryRingHeader();
  slots_ = reinterpret_cast<TelemetrySlot*>(bytes + headerBytes());
  for (std::uint32_t i = 0; i < capacity; ++i) new (&slots_[i]) TelemetrySlot();
  header_->capacity = capacity;
  header_->recordSize = sizeof(TelemetryRecord);
  header_->version = kTelemetryVersion;
  header_->writerAlive.store(1, std::memory_order_relaxed);
  // Magic last: a reader that sees it sees a complete header.
  std::atomic_thread_fence(std::memory_order_release);
  header_->magic = kTelemetryMagic;
}

void TelemetryWriter::push(const TelemetryRecord& record) noexcept {
  if (!header_ || capacity_ == 0) return;
  const std::uint64_t i = header_->written.load(std::memory_order_relaxed);
  TelemetrySlot& slot = slots_[i % capacity_];
  slot.stamp.store(2 * i + 1, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);
  std::memcpy(static_cast<void*>(&slot.record), &record, sizeof record);
  slot.stamp.store(2 * i + 2, std::memory_order_release);
  header_->written.store(i + 1, std::memory_order_release);
}

void TelemetryWriter::markSafetyStop(std::uint64_t tick) noexcept {
  if (!header_) return;
  header_->safetyStopTick.store(tick, std::memory_order_relaxed);
  header_->safetyStops.fetch_add(1, std::memory_order_release);
}

void TelemetryWriter::markStopped() noexcept {
  if (header_) header_->writerAlive.store(0, std::memory_order_release);
}

bool TelemetryReader::attach(const void* memory, std::size_t bytes, const char** reason) noexcept {
  const char* why = nullptr;
  const auto* h = static_cast<const TelemetryRingHeader*>(memory);
  if (bytes < headerBytes()) {
    why = "segment smaller than the ring header";
  } else if (h->magic != kTelemetryMagic) {
    why = "bad magic (not an isc telemetry ring, or not initialised yet)";
  } else if (h->version != kTelemetryVersion) {
    why = "unsupported telemetry ring version";
  } else if (h->recordSize != sizeof(TelemetryRecord)) {
    why = "record size differs from this build's (firmware and reader built from different sources)";
  } else if (h->capacity == 0 || telemetryRingBytes(h->capacity) > bytes) {
    why = "capacity does not fit the segment";
  }
  if (why) {
    if (reason) *reason = why;
    return false;
  }
  std::atomic_thread_fence(std::memory_order_acquire);
  header_ = h;
  slots_ = reinterpret_cast<const TelemetrySlot*>(static_cast<const unsigned char*>(memory) + headerBytes());
  capacity_ = h->capacity;
  next_ = 0;
  lost_ = 0;
  broken_ = false;
  return true;
}

bool TelemetryReader::readSlot(std::uint64_t index, TelemetryRecord& out) const noexcept {
  const TelemetrySlot& slot = slots_[index % capacity_];
  const std::uint64_t expected = 2 * index + 2;
  if (slot.stamp.load(std::memory_order_acquire) != expected) return false;
  std::memcpy(&out, static_cast<const void*>(&slot.record), sizeof out);
  std::atomic_thread_fence(std::memory_order_acquire);
  return slot.stamp.load(std::memory_order_relaxed) == expected;
}

std::size_t TelemetryReader::drain(TelemetryRecord* out, std::size_t max) noexcept {
  if (!header_ || broken_) return 0;
  const std::uint64_t written = header_->written.load(std::memory_order_acquire);
  if (written < next_ || header_->magic != kTelemetryMagic || header_->capacity != capacity_) {
    broken_ = true;  // not the ring that was attached any more
    return 0;
  }
  if (written - next_ > capacity_) {
    lost_ += written - next_ - capacity_;
    next_ = written - capacity_;
  }
  std::size_t n = 0;
  while (next_ < written && n < max) {
    if (readSlot(next_, out[n])) {
      ++n;
    } else {
      ++lost_;  // overwritten while we read it
    }
    ++next_;
  }
  return n;
}

std::size_t TelemetryReader::snapshot(TelemetryRecord* out, std::size_t max) const noexcept {
  if (!header_) return 0;
  const std::uint64_t written = header_->written.load(std::memory_order_acquire);
  const std::uint64_t count = written < capacity_ ? written : capacity_;
  std::size_t n = 0;
  for (std::uint64_t i = written - count; i < written && n < max; ++i) {
    if (readSlot(i, out[n])) ++n;
  }
  return n;
}

std::uint64_t TelemetryReader::safetyStops() const noexcept {
  return header_ ? header_->safetyStops.load(std::memory_order_acquire) : 0;
}
std::uint64_t TelemetryReader::safetyStopTick() const noexcept {
  return header_ ? header_->safetyStopTick.load(std::memory_order_acquire) : 0;
}
bool TelemetryReader::writerAlive() const noexcept {
  return header_ && header_->writerAlive.load(std::memory_order_acquire) != 0;
}
std::uint64_t TelemetryReader::written() const noexcept {
  return header_ ? header_->written.load(std::memory_order_acquire) : 0;
}

}  // namespace isc
