#include "drivers/vision_shm/vision_shm_record.hpp"

#include <bit>
#include <cmath>


namespace isc::drivers::vision_shm {

std::uint32_t checksum(const Words& words) noexcept {
  return recordChecksum<kChecksum>(kHeaderWord, words);
}

void pack(const Values& v, Words& w) noexcept {
  putPose(v.cTo, w, kCtoP, kCtoQ);
  putPose(v.cTg, w, kCtgP, kCtgQ);
  w[kCaptureTime] = std::bit_cast<std::uint64_t>(v.captureTime);
  w[kSequence] = v.sequence;
  w[kQuality] = std::uint64_t{v.cToQuality} | (std::uint64_t{v.cTgQuality} << 8);
  w[kChecksum] = checksum(w);
}

Validation unpack(const Words& w, double tolerance, Values& v) noexcept {
  if (w[kChecksum] != checksum(w)) return Validation::kBadChecksum;
  bool finite = getPose(w, kCtoP, kCtoQ, v.cTo);
  finite = getPose(w, kCtgP, kCtgQ, v.cTg) && finite;
  v.captureTime = std::bit_cast<double>(w[kCaptureTime]);
  if (!finite || !std::isfinite(v.captureTime)) return Validation::kNonFinite;
  if (!unitQuaternion(v.cTo, tolerance) || !unitQuaternion(v.cTg, tolerance)) return Validation::kNotUnitQuaternion;
  v.sequence = w[kSequence];
  if ((w[kQuality] >> 16) != 0) return Validation::kBadQuality;
  v.cToQuality = static_cast<std::uint8_t>(w[kQuality] & 0xFFu);
  v.cTgQuality = static_cast<std::uint8_t>((w[kQuality] >> 8) & 0xFFu);
  if (v.cToQuality > 2 || v.cTgQuality > 2) return Validation::kBadQuality;
  return Validation::kOk;
}

void writeRecord(Record& r, const Words& words) noexcept {
  const std::uint64_t s =
      r.seqlock.load(std::memory_order_relaxed) | 1u;  // odd (also repairs a dead writer's odd value)
  r.seqlock.store(s, std::memory_order_relaxed);
  std::atomic_thread_fence(std::memory_order_release);  // the odd value is visible before any payload word
  for (std::size_t i = 0; i < kPayloadWords; ++i) r.payload[i].store(words[i], std::memory_order_relaxed);
  r.seqlock.store(s + 1, std::memory_order_release);  // even: the payload words are visible before it
}

ReadResult readRecord(const Record& r, Words& words, int maxAttempts, int& attemptsUsed) noexcept {
  attemptsUsed = 0;
  for (int a = 0; a < maxAttempts; ++a) {
    ++attemptsUsed;
    const std::uint64_t s1 = r.seqlock.load(std::memory_order_acquire);
    if ((s1 & 1u) != 0) continue;
    for (std::size_t i = 0; i < kPayloadWords; ++i) words[i] = r.payload[i].load(std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_acquire);  // the copy is complete before the re-check
    if (r.seqlock.load(std::memory_order_relaxed) == s1) return ReadResult::kOk;
  }
  return ReadResult::kBusy;
}

}  // namespace isc::drivers::vision_shm
