// libFuzzer harness: the vision shared-memory record (drivers/vision_shm/vision_shm_record.hpp)
// as a reader sees it: raw bytes of a Record (header, seqlock, 18 payload words),
// read through the seqlock, header-checked as the reader does, then unpack()ed.
//
// Input layout: byte 0: bit 0 "repair the checksum word" (so validation gets past the
// CRC), bits 1-3 pick the quaternion tolerance; then up to sizeof(Record) bytes
// (zero-padded) as little-endian 64-bit words.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>

#include "drivers/vision_shm/vision_shm_record.hpp"

namespace {
namespace vs = isc::drivers::vision_shm;

#define ISC_FUZZ_CHECK(cond) \
  do {                       \
    if (!(cond)) __builtin_trap(); \
  } while (0)

constexpr std::array<double, 8> kTolerance{1e-6, 0.0, 1e-3, 0.1, 1.0, 1e-12, 1e300, -1.0};

std::uint64_t word(const std::uint8_t* p) {
  std::uint64_t w = 0;
  for (int i = 7; i >= 0; --i) w = (w << 8) | p[i];
  return w;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t mode = data[0];
  std::array<std::uint8_t, sizeof(vs::Record)> raw{};
  std::memcpy(raw.data(), data + 1, std::min(size - 1, raw.size()));

  auto record = std::make_unique<vs::Record>();
  record->header.store(word(raw.data()), std::memory_order_relaxed);
  record->seqlock.store(word(raw.data() + 8), std::memory_order_relaxed);
  for (std::size_t i = 0; i < vs::kPayloadWords; ++i)
    record->payload[i].store(word(raw.data() + 16 + 8 * i), std::memory_order_relaxed);

  vs::Words words{};
  int attempts = 0;
  const vs::ReadResult rr = vs::readRecord(*record, words, 1 + (mode >> 4), attempts);
  ISC_FUZZ_CHECK(attempts >= 1 && attempts <= 1 + (mode >> 4));
  const bool odd = (record->seqlock.load(std::memory_order_relaxed) & 1u) != 0;
  ISC_FUZZ_CHECK((rr == vs::ReadResult::kBusy) == odd);
  if (rr != vs::ReadResult::kOk) {
    // The fuzzer still gets to validate the words: a reader never would, but
    // unpack() must be safe for any 18 words.
    for (std::size_t i = 0; i < vs::kPayloadWords; ++i) words[i] = record->payload[i].load(std::memory_order_relaxed);
  }
  // (The reader also rejects a header word other than kHeaderWord before unpacking;
  // the harness validates regardless, so a bad header does not hide unpack().)

  if ((mode & 1u) != 0) words[vs::kChecksum] = vs::checksum(words);
  const double tolerance = kTolerance[(mode >> 1) & 7u];
  vs::Values v{};
  const vs::Validation r = vs::unpack(words, tolerance, v);
  ISC_FUZZ_CHECK(r <= vs::Validation::kBadQuality);
  if ((mode & 1u) != 0) ISC_FUZZ_CHECK(r != vs::Validation::kBadChecksum);
  if (r == vs::Validation::kOk) {
    ISC_FUZZ_CHECK(v.cToQuality <= 2 && v.cTgQuality <= 2 && std::isfinite(v.captureTime));
    // pack(unpack(w)) == w for a valid record, and the writer/reader pair round-trips it.
    vs::Words again{};
    vs::pack(v, again);
    ISC_FUZZ_CHECK(again == words);
    vs::writeRecord(*record, again);
    vs::Words back{};
    ISC_FUZZ_CHECK(vs::readRecord(*record, back, 1, attempts) == vs::ReadResult::kOk);
    ISC_FUZZ_CHECK(back == words);
  }
  return 0;
}
