#pragma once
// The scene-truth record (docs/protocols.md, "Scene truth shared memory"): what a
// simulated cell publishes for the ViSP tracker's `sim:` source to render — the true
// poses of the tagged object and gripper in the camera frame at one instant. Fixed,
// versioned, 64-bit words under a seqlock (drivers/common/seqlock.hpp) with a CRC-32, the
// same conventions as the vision record; a different magic, so neither segment is ever
// mistaken for the other.
#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "drivers/common/seqlock.hpp"
#include "drivers/vision_shm/vision_shm_record.hpp"

namespace isc::drivers::scene_truth {

inline constexpr std::uint32_t kMagic = 0x54534349u;  // "ICST"
inline constexpr std::uint16_t kVersion = 1;

/// Word indices of the payload.
enum Word : std::size_t {
  kCtoP = 0,         // 3 words: cTo translation x, y, z (m), IEEE-754 double bits
  kCtoQ = 3,         // 4 words: cTo unit quaternion w, x, y, z
  kCtgP = 7,         // 3 words: cTg translation (m)
  kCtgQ = 10,        // 4 words: cTg unit quaternion w, x, y, z
  kSceneTime = 14,   // the instant the poses are true, CLOCK_MONOTONIC (s) (simulated time in lock-step)
  kSequence = 15,    // writer's sample counter, 1, 2, … (uint64; continued across writer restarts)
  kPresence = 16,    // bit 0: the object is in the scene, bit 1: the gripper is; other bits 0
  kChecksum = 17,    // CRC-32 of the header word and words 0..16 as little-endian bytes
  kPayloadWords = 18,
};

inline constexpr std::uint64_t kObjectPresent = 1u;
inline constexpr std::uint64_t kGripperPresent = 2u;

/// header word: magic | version << 32 | kPayloadWords << 48.
inline constexpr std::uint64_t kHeaderWord =
    std::uint64_t{kMagic} | (std::uint64_t{kVersion} << 32) | (std::uint64_t{kPayloadWords} << 48);

using Record = SeqlockRecord<kPayloadWords>;
static_assert(std::atomic<std::uint64_t>::is_always_lock_free, "the record is shared between processes");
static_assert(std::is_standard_layout_v<Record>);
static_assert(sizeof(Record) == 8 * (2 + kPayloadWords));
static_assert(alignof(Record) == 8);

using Words = std::array<std::uint64_t, kPayloadWords>;

struct Values {
  vision_shm::PoseValues cTo{};  ///< object in the camera frame
  vision_shm::PoseValues cTg{};  ///< gripper in the camera frame
  double sceneTime = 0.0;        ///< s
  std::uint64_t sequence = 0;
  bool objectPresent = true;
  bool gripperPresent = true;
};

enum class Validation : std::uint8_t { kOk, kBadChecksum, kNonFinite, kNotUnitQuaternion, kBadPresence };

std::uint32_t checksum(const Words& words) noexcept;
/// Fills words from v, checksum included.
void pack(const Values& v, Words& words) noexcept;
/// Checks and decodes: checksum, finite values, |q| within quaternionTolerance of 1, presence bits.
Validation unpack(const Words& words, double quaternionTolerance, Values& v) noexcept;

}  // namespace isc::drivers::scene_truth
