#pragma once
// What both C writer libraries (isc_vision_writer.h, isc_scene_truth.h) do alike when they
// open their segment and take a pose: one place, so the two segments keep one set of rules
// (the name, the refused permission bits, the mode applied with fchmod despite the umask,
// the optional group, a foreign or old layout reset, the previous writer's sequence
// continued). No libstdc++ beyond the C headers: C programs link these libraries.
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "drivers/vision_shm/isc_vision_writer.h"
#include "drivers/vision_shm/vision_shm_record.hpp"

namespace isc::drivers::vision_shm {

/// Writes "<kind> shm <name>: <what>[: strerror(code)]" into err (size bytes, may be 0).
void describeFailure(char* err, std::size_t size, const char* kind, const char* name, const char* what,
                     int code) noexcept;

/// Creates (or reopens) and maps `size` bytes of the segment `name` with permission bits
/// `mode` and, when `group` is neither NULL nor "", that group (a name or a number as text).
/// nullptr on failure, the reason in err.
void* openWriterSegment(const char* kind, const char* name, unsigned mode, const char* group, std::size_t size,
                        char* err, std::size_t errSize) noexcept;

/// A finite pose with a unit quaternion (|q| within 1e-6) copied into out; false otherwise.
bool copyPose(const isc_vision_pose* in, PoseValues& out) noexcept;

/// A record as a new writer finds it: a foreign or old layout (or zero-filled) is reset to
/// an empty even record; a current one keeps its sequence, which the new writer continues.
/// Returns the sequence to continue from.
template <class Record, class Word>
std::uint64_t adoptRecord(Record& r, Word headerWord, std::size_t sequenceIndex) noexcept {
  if (r.header.load(std::memory_order_relaxed) != headerWord) {
    r.seqlock.store(r.seqlock.load(std::memory_order_relaxed) | 1u, std::memory_order_relaxed);
    r.header.store(headerWord, std::memory_order_relaxed);
    r.seqlock.fetch_add(1, std::memory_order_release);
    return 0;
  }
  return r.payload[sequenceIndex].load(std::memory_order_relaxed);
}

}  // namespace isc::drivers::vision_shm
