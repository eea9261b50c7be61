// libFuzzer harness: VisionShmReader::latest() (drivers/vision_shm/vision_shm_reader.hpp) on
// arbitrary segment contents, changing between calls as a foreign or broken writer would.
//
// Input: byte 0: bit 0 "repair the checksum word" of each state; then states of
// sizeof(Record) bytes (header, seqlock, 18 payload words), each loaded into the record
// before one latest() call.
// Properties: a newSample is finite, its rotations are rotations, its quality codes known;
// a reading that is not new returns the last good sample unchanged; nothing crashes.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "drivers/vision_shm/vision_shm_reader.hpp"
#include "drivers/vision_shm/vision_shm_record.hpp"

namespace {
namespace vs = isc::drivers::vision_shm;

#define ISC_FUZZ_CHECK(cond) \
  do {                       \
    if (!(cond)) __builtin_trap(); \
  } while (0)

std::uint64_t word(const std::uint8_t* p) {
  std::uint64_t w = 0;
  for (int i = 7; i >= 0; --i) w = (w << 8) | p[i];
  return w;
}

bool rotation(const isc::Mat3& R) {
  return R.allFinite() && (R.transpose() * R - isc::Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-9 &&
         std::fabs(R.determinant() - 1.0) < 1e-9;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const bool repair = (data[0] & 1u) != 0;
  auto record = std::make_unique<vs::Record>();
  isc::drivers::VisionShmReaderConfig config;
  config.maxAttempts = 2;
  isc::drivers::VisionShmReader reader(config, record.get());
  constexpr std::size_t kState = sizeof(vs::Record);
  isc::hal::VisionReading previous;
  for (std::size_t at = 1; at + kState <= size && at < 1 + 16 * kState; at += kState) {
    const std::uint8_t* s = data + at;
    vs::Words words{};
    for (std::size_t i = 0; i < vs::kPayloadWords; ++i) words[i] = word(s + 16 + 8 * i);
    if (repair) words[vs::kChecksum] = vs::checksum(words);
    record->header.store(repair ? vs::kHeaderWord : word(s), std::memory_order_relaxed);
    record->seqlock.store(repair ? (word(s + 8) & ~std::uint64_t{1}) : word(s + 8), std::memory_order_relaxed);
    for (std::size_t i = 0; i < vs::kPayloadWords; ++i) record->payload[i].store(words[i], std::memory_order_relaxed);
    const isc::hal::VisionReading r = reader.latest();
    if (r.status == isc::hal::VisionReadStatus::kNewSample) {
      ISC_FUZZ_CHECK(r.sample.cTo.p.allFinite() && r.sample.cTg.p.allFinite());
      ISC_FUZZ_CHECK(rotation(r.sample.cTo.R) && rotation(r.sample.cTg.R));
      ISC_FUZZ_CHECK(std::isfinite(r.sample.captureTime));
      ISC_FUZZ_CHECK(static_cast<int>(r.sample.cToQuality) <= 2 && static_cast<int>(r.sample.cTgQuality) <= 2);
    } else if (previous.status != isc::hal::VisionReadStatus::kNoSample && r.status != isc::hal::VisionReadStatus::kNoSample) {
      ISC_FUZZ_CHECK(r.sample.sequence == previous.sample.sequence);  // the last good one, untouched
    }
    if (r.status == isc::hal::VisionReadStatus::kNewSample || previous.status == isc::hal::VisionReadStatus::kNoSample) {
      previous = r;
    }
  }
  return 0;
}
