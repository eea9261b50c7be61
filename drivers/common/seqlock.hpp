#pragma once
// A single-writer seqlock over a fixed record of 64-bit words shared between processes
// (the protocol of docs/protocols.md, "Vision shared memory"): every word is a lock-free
// std::atomic<uint64_t> accessed relaxed between the protocol's fences, so a concurrent
// read is never a data race; a copy that straddles a write is caught by the counter.
// Header-only, no allocation, no system call. Used by the scene-truth record
// (drivers/vision_shm/scene_truth_record.hpp); the vision record keeps its own copy of
// the same protocol (vision_shm_record.cpp) and could move onto this one.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace isc::drivers {

/// header (layout identification), seqlock (even: stable, odd: a write in progress), payload.
template <std::size_t N>
struct SeqlockRecord {
  std::atomic<std::uint64_t> header;
  std::atomic<std::uint64_t> seqlock;
  std::array<std::atomic<std::uint64_t>, N> payload;
};

/// Writer side (single writer): odd, release fence, the words, even with release. An odd
/// value left by a writer that died mid-write is repaired by the next write.
template <std::size_t N>
void seqlockWrite(SeqlockRecord<N>& r, const std::array<std::uint64_t, N>& words) noexcept {
  const std::uint64_t s = r.seqlock.load(std::memory_order_relaxed) | 1u;
  r.seqlock.store(s, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);  // the odd value is visible before any payload word
  for (std::size_t i = 0; i < N; ++i) r.payload[i].store(words[i], std::memory_order_relaxed);
  r.seqlock.store(s + 1, std::memory_order_release);  // even: the payload words are visible before it
}

/// Reader side: at most maxAttempts copies; false when every attempt found the counter odd
/// or changed under the copy (the writer busy, or dead mid-write). Never blocks.
template <std::size_t N>
bool seqlockRead(const SeqlockRecord<N>& r, std::array<std::uint64_t, N>& words, int maxAttempts,
                 int& attemptsUsed) noexcept {
  attemptsUsed = 0;
  for (int a = 0; a < maxAttempts; ++a) {
    ++attemptsUsed;
    const std::uint64_t s1 = r.seqlock.load(std::memory_order_acquire);
    if ((s1 & 1u) != 0) continue;
    for (std::size_t i = 0; i < N; ++i) words[i] = r.payload[i].load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);  // the copy is complete before the re-check
    if (r.seqlock.load(std::memory_order_relaxed) == s1) return true;
  }
  return false;
}

}  // namespace isc::drivers
