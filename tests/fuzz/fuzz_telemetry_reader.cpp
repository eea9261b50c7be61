// libFuzzer harness: TelemetryReader::attach/drain/snapshot (firmware/telemetry/
// telemetry_ring.hpp) on an arbitrary ring: the recorder maps memory another process wrote.
//
// Input: byte 0 and 1: the segment size in slots' worth (0-255) plus a remainder; then the
// bytes of the segment (zero-padded); then, after attach, pairs of 8 bytes rewriting the
// header's `written` count between drains, as a writer (or a stranger) would.
// Properties: attach refuses what does not fit; drain and snapshot return at most what they
// were given room for and never read outside the segment (AddressSanitizer); a count that
// goes backwards breaks the reader for good.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "firmware/telemetry/telemetry_ring.hpp"

#define ISC_FUZZ_CHECK(cond) \
  do {                       \
    if (!(cond)) __builtin_trap(); \
  } while (0)

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  const std::size_t bytes = static_cast<std::size_t>(data[0]) * sizeof(isc::TelemetrySlot) / 4 + data[1];
  // 64-byte aligned like a mapping (the allocation rounded up to the alignment).
  struct Free {
    void operator()(unsigned char* p) const { std::free(p); }
  };
  const std::size_t rounded = (bytes + 64) / 64 * 64;
  std::unique_ptr<unsigned char, Free> storage(static_cast<unsigned char*>(std::aligned_alloc(64, rounded)));
  unsigned char* memory = storage.get();
  std::memset(memory, 0, rounded);
  const std::size_t body = std::min(size - 2, bytes);
  std::memcpy(memory, data + 2, body);
  isc::TelemetryReader reader;
  const char* why = nullptr;
  if (!reader.attach(memory, bytes, &why)) {
    ISC_FUZZ_CHECK(why != nullptr);
    return 0;
  }
  ISC_FUZZ_CHECK(reader.capacity() > 0 && isc::telemetryRingBytes(reader.capacity()) <= bytes);
  std::vector<isc::TelemetryRecord> out(reader.capacity());
  auto* header = reinterpret_cast<isc::TelemetryRingHeader*>(memory);
  bool broken = false;
  for (std::size_t at = 2 + body; at + 8 <= size; at += 8) {
    std::uint64_t written = 0;
    std::memcpy(&written, data + at, 8);
    header->written.store(written, std::memory_order_relaxed);
    const std::size_t n = reader.drain(out.data(), out.size());
    ISC_FUZZ_CHECK(n <= out.size());
    ISC_FUZZ_CHECK(reader.snapshot(out.data(), out.size()) <= out.size());
    if (broken) ISC_FUZZ_CHECK(n == 0);  // once broken, for good
    broken = reader.broken();
  }
  return 0;
}
