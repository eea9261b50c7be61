#pragma once
// The shared-memory vision record (docs/protocols.md, "Vision shared memory"): one
// fixed, versioned record of 64-bit words guarded by a seqlock. Every word is a
// lock-free std::atomic<uint64_t> accessed relaxed, with the fences of the seqlock
// protocol, so a concurrent read is never a data race; a torn copy is caught by the
// sequence counter and, as a second line, by the CRC-32 word.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "drivers/vision_shm/pose_words.hpp"

namespace isc::drivers::vision_shm {

inline constexpr std::uint32_t kMagic = 0x53564349u;  // "ICVS"
inline constexpr std::uint16_t kVersion = 1;

/// Word indices of the payload.
enum Word : std::size_t {
  kCtoP = 0,          // 3 words: cTo translation x, y, z (m), IEEE-754 double bits
  kCtoQ = 3,          // 4 words: cTo unit quaternion w, x, y, z
  kCtgP = 7,          // 3 words: cTg translation (m)
  kCtgQ = 10,         // 4 words: cTg unit quaternion w, x, y, z
  kCaptureTime = 14,  // capture time, CLOCK_MONOTONIC (s), double bits
  kSequence = 15,     // writer's sample counter, 1, 2, … (uint64)
  kQuality = 16,      // byte 0: cTo quality, byte 1: cTg quality (0 ok, 1 degraded, 2 lost)
  kChecksum = 17,     // CRC-32 of the header word and words 0..16 as little-endian bytes
  kPayloadWords = 18,
};

/// header word: magic | version << 32 | kPayloadWords << 48.
inline constexpr std::uint64_t kHeaderWord =
    std::uint64_t{kMagic} | (std::uint64_t{kVersion} << 32) | (std::uint64_t{kPayloadWords} << 48);

struct Record {
  std::atomic<std::uint64_t> header;
  std::atomic<std::uint64_t> seqlock;  ///< even: stable; odd: a write is in progress
  std::array<std::atomic<std::uint64_t>, kPayloadWords> payload;
};
static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the record is shared between processes");
static_assert(std::is_standard_layout_v<Record>);
static_assert(sizeof(Record) == 8 * (2 + kPayloadWords));
static_assert(alignof(Record) == 8);

using Words = std::array<std::uint64_t, kPayloadWords>;

struct Values {
  PoseValues cTo{};
  PoseValues cTg{};
  double captureTime = 0.0;  ///< s
  std::uint64_t sequence = 0;
  std::uint8_t cToQuality = 2;
  std::uint8_t cTgQuality = 2;
};

enum class Validation : std::uint8_t { kOk, kBadChecksum, kNonFinite, kNotUnitQuaternion, kBadQuality };

std::uint32_t checksum(const Words& words) noexcept;
/// Fills words from v, checksum included.
void pack(const Values& v, Words& words) noexcept;
/// Checks and decodes: checksum, finite values, |q| within quaternionTolerance of 1, quality codes.
Validation unpack(const Words& words, double quaternionTolerance, Values& v) noexcept;

/// Writer side of the seqlock (single writer).
void writeRecord(Record& record, const Words& words) noexcept;

enum class ReadResult : std::uint8_t { kOk, kBusy };
/// Reader side: at most maxAttempts copies; busy when every attempt found the
/// seqlock odd or changed under the copy. Never blocks, no system call.
ReadResult readRecord(const Record& record, Words& words, int maxAttempts, int& attemptsUsed) noexcept;

}  // namespace isc::drivers::vision_shm
